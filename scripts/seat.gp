# Seat against CG from `ridefrf comfort MODEL --road R --speed A:B:N` with a
# seat in the model (seat_rms_acc_wk) and, best, --at at the seat's position
# (point_rms_acc_wk: the floor under the seat): (top) the ISO 2631-1 Wk RMS
# at the CG, on the floor and on the seat, and the vibration total value
# vtv, with the ISO 2631-1 C.2.3 comfort limits; (bottom) the seat's
# effective amplitude transmissibility, SEAT = seat Wk RMS / floor Wk RMS in %
# (over the CG's when there is no --at), below 100 % where the cushion
# isolates.
#   gnuplot -e "in='comfort.dat'; out='seat.png'" scripts/seat.gp
# Optional: ttl='title' (default: the table's model and road lines).
if (!exists("in") || !exists("out")) { print "usage: gnuplot -e \"in='comfort.dat'; out='seat.png'\" seat.gp"; exit status 2 }
dir = system("dirname '" . ARG0 . "'")
info(w, extra) = system(sprintf("awk -v what=%s %s -f '%s/tabinfo.awk' '%s'", w, extra, dir, in))
cols = info("cols", "")
col(n) = sum [i = 1:words(cols)] (word(cols, i) eq n ? i : 0)
c_v = col("speed_mps"); c_wk = col("rms_acc_wk"); c_s = col("seat_rms_acc_wk")
c_p = col("point_rms_acc_wk"); c_vtv = col("vtv")
if (c_v == 0 || c_wk == 0 || c_s == 0) { print "seat.gp: ", in, ": not a comfort speed sweep with a seat (need speed_mps rms_acc_wk seat_rms_acc_wk columns)"; exit status 1 }
ov = info("overrides", "")
pw = 1100; ph = 850; fs = 11
wrapw = int(pw / (0.8 * fs))
at = system(sprintf("sed -n 's/.*point_\\* at the body point x = \\([^ ]*\\) m, y = \\([^ ]*\\) m.*/x = \\1 m, y = \\2 m/p' '%s'", in))
if (!exists("ttl")) { ttl = info("meta", "-v key=model") . (ov ne "" ? ", with " . ov : "") . "\n" . \
    system(sprintf("awk -v what=meta -v key=road -v wrap=%d -f '%s/tabinfo.awk' '%s' | sed '1s/^/road: /'", wrapw - 6, dir, in)) }
ref = c_p > 0 ? "floor" : "CG"

stats in using c_v nooutput
kmh_span = 3.6 * (STATS_max - STATS_min)
kmh_step = 10 ** floor(log10(kmh_span / 10))
kmh_step = kmh_span / kmh_step <= 10 ? kmh_step : kmh_span / (2 * kmh_step) <= 10 ? 2 * kmh_step : \
           kmh_span / (5 * kmh_step) <= 10 ? 5 * kmh_step : 10 * kmh_step

load dir . "/term.gp"
set multiplot layout 2,1 title ttl
set lmargin 12; set rmargin 40
set grid xtics ytics
set key outside right top
set autoscale xfix
set link x2 via x * 3.6 inverse x / 3.6
set x2tics kmh_step
set x2label "speed, km/h"
set xtics nomirror
set yrange [0:*]
set offsets 0, 0, graph 0.1, 0
set ylabel "Wk-weighted RMS acceleration, m/s²"
set tmargin 5
# the ISO 2631-1 comfort limits, labelled at the right end
set label 1 "a little uncomfortable from 0.315" at graph 1, first 0.315 right offset -0.5,-0.6 font ",9" front
set label 2 "fairly uncomfortable from 0.63" at graph 1, first 0.63 right offset -0.5,-0.6 font ",9" front
set label 3 "uncomfortable from 1" at graph 1, first 1.0 right offset -0.5,-0.6 font ",9" front
plot in using c_v:c_wk with linespoints lw 2 pt 7 ps 0.6 lc 1 title "CG (rms_acc_wk)", \
     (c_p > 0 ? in : NaN) using c_v:c_p with linespoints lw 2 pt 5 ps 0.6 lc 2 title "floor at the point (point_rms_acc_wk)", \
     in using c_v:c_s with linespoints lw 2.5 pt 9 ps 0.7 lc 7 title "seat (seat_rms_acc_wk)", \
     (c_vtv > 0 ? in : NaN) using c_v:c_vtv with lines lw 1.5 dt 2 lc "black" title "vtv (seat, pitch, roll)", \
     0.315 with lines dt 4 lw 1 lc "gray40" notitle, 0.63 with lines dt 4 lw 1 lc "gray40" notitle, \
     1.0 with lines dt 4 lw 1 lc "gray40" title "ISO 2631-1 C.2.3 limits"
unset label
set tmargin 1
unset x2label
set format x2 ""
set xlabel "speed, m/s"
set ylabel sprintf("SEAT = seat / %s Wk RMS, %%", ref)
set yrange [0:*]
set offsets 0, 0, graph 0.1, 0
plot in using c_v:(100 * column(c_s) / column(c_p > 0 ? c_p : c_wk)) with linespoints lw 2.5 pt 9 ps 0.7 lc 7 \
        title sprintf("SEAT (seat over %s)", ref), \
     100 with lines dt 2 lw 1.5 lc "black" title "100 % (no isolation)"
unset multiplot
