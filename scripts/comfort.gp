# Comfort versus speed from `ridefrf comfort MODEL --road ROAD --speed A:B:N`
# (the speed-sweep table, one row per speed, every key a column).
#   gnuplot -e "in='comfort.dat'; out='comfort.png'" scripts/comfort.gp
# Panels: (1) RMS body acceleration, unweighted (rms_acc, on which the ride
# band is judged) and ISO 2631-1 Wk weighted (rms_acc_wk, on which the comfort
# label is judged), with the 0.04 g and 0.06 g band limits (0.3923 and
# 0.5884 m/s^2) and the ISO 2631-1 0.315 m/s^2 line; (2) RMS wheel
# acceleration (rms_wheel_acc); (3) RMS suspension travel and RMS dynamic tire
# force over the static load.
# Optional:
#   ttl='title'   (default: the table's model and road lines)
#   mark=V        a vertical line at speed V (m/s), e.g. mark=6.94444 (25 km/h),
#                 labelled with V in m/s and km/h (or marktxt='text')
#   pts='file'    extra points: rows 'speed_mps value panel "label" side'
#                 (panel 1 or 2; the label in double quotes, written to the
#                 right of the point for side 1, to the left for side -1),
#                 e.g. a paper's numbers
if (!exists("in") || !exists("out")) { print "usage: gnuplot -e \"in='comfort.dat'; out='comfort.png'\" comfort.gp"; exit status 2 }
dir = system("dirname '" . ARG0 . "'")
info(w, extra) = system(sprintf("awk -v what=%s %s -f '%s/tabinfo.awk' '%s'", w, extra, dir, in))
cols = info("cols", "")
col(n) = sum [i = 1:words(cols)] (word(cols, i) eq n ? i : 0)
c_v = col("speed_mps"); c_acc = col("rms_acc"); c_wk = col("rms_acc_wk")
c_wheel = col("rms_wheel_acc"); c_tr = col("rms_travel"); c_tf = col("rms_tire_force_ratio")
if (c_v == 0 || c_acc == 0 || c_wk == 0) { print "comfort.gp: ", in, ": not a comfort speed sweep (need speed_mps rms_acc rms_acc_wk columns)"; exit status 1 }
ov = info("overrides", "")
pw = 1150; ph = 1050; fs = 11
# the road line's details folded to the image's width (0.8 fs px a character)
wrapw = int(pw / (0.8 * fs))
if (!exists("ttl")) { ttl = info("meta", "-v key=model") . (ov ne "" ? ", with " . ov : "") . "\n" . \
    system(sprintf("awk -v what=meta -v key=road -v wrap=%d -f '%s/tabinfo.awk' '%s' | sed '1s/^/road: /'", wrapw - 6, dir, in)) }
g0 = 9.80665
smooth_lim = 0.04 * g0
medium_lim = 0.06 * g0
iso_lim = 0.315

load dir . "/term.gp"
set multiplot layout 3,1 title ttl
set lmargin 12; set rmargin 42
set grid xtics ytics
set key outside right top
set autoscale xfix
set link x2 via x * 3.6 inverse x / 3.6
# km/h ticks on round numbers: the smallest step of 1, 2, 5, 10 x 10^k giving at most 10
stats in using c_v nooutput
kmh_span = 3.6 * (STATS_max - STATS_min)
kmh_step = 10 ** floor(log10(kmh_span / 10))
kmh_step = kmh_span / kmh_step <= 10 ? kmh_step : kmh_span / (2 * kmh_step) <= 10 ? 2 * kmh_step : \
           kmh_span / (5 * kmh_step) <= 10 ? 5 * kmh_step : 10 * kmh_step
set x2tics kmh_step
set mx2tics
set x2label "speed, km/h"
if (exists("mark")) {
    set arrow 1 from mark, graph 0 to mark, graph 1 nohead dt 3 lw 1.5 lc "black"
    if (!exists("marktxt")) { marktxt = sprintf("%.4g m/s = %.4g km/h", mark, 3.6 * mark) }
    set label 5 marktxt at mark, graph 0.93 left offset 0.6,0 front
}
set yrange [0:*]
set ylabel "RMS body acceleration, m/s²"
set tmargin 5
pts_ok = exists("pts")
curves1 = "in using c_v:c_acc with linespoints lw 2 pt 7 ps 0.6 title 'rms_acc (unweighted)', " . \
    "'' using c_v:c_wk with linespoints lw 2 pt 5 ps 0.6 title 'rms_acc_wk (ISO 2631-1 Wk)', " . \
    "smooth_lim with lines dt 2 lw 1.5 lc 'forest-green' title '0.04 g = 0.3923 m/s² (band)', " . \
    "medium_lim with lines dt 2 lw 1.5 lc 'red' title '0.06 g = 0.5884 m/s² (band)', " . \
    "iso_lim with lines dt 4 lw 1.5 lc 'gray30' title '0.315 m/s² (ISO 2631-1, Wk)'"
points(n) = sprintf(", pts using 1:($3 == %d ? $2 : NaN) with points pt 9 ps 1.6 lc 'black' title 'given points (labelled)', " . \
    "pts using 1:($3 == %d && $5 >= 0 ? $2 : NaN):4 with labels offset 1.2,0 left notitle, " . \
    "pts using 1:($3 == %d && $5 < 0 ? $2 : NaN):4 with labels offset -1.2,0 right notitle", n, n, n)
eval "plot " . curves1 . (pts_ok ? points(1) : "")
set tmargin 1
unset label 5
unset x2label
set format x2 ""
if (c_wheel > 0) {
    set ylabel "RMS wheel acceleration, m/s²"
    curves2 = "in using c_v:c_wheel with linespoints lw 2 pt 7 ps 0.6 lc 3 title 'rms_wheel_acc'"
    eval "plot " . curves2 . (pts_ok ? points(2) : "")
} else {
    set ylabel "RMS wheel acceleration"
    set label 4 "no rms_wheel_acc column" at graph 0.5, graph 0.5 center
    plot NaN notitle
    unset label 4
}
set xlabel "speed, m/s"
set ylabel "RMS suspension travel, mm"
set y2label "RMS dynamic tire force / static load"
set y2tics
set y2range [0:*]
set ytics nomirror
plot in using c_v:(1000 * column(c_tr)) with linespoints lw 2 pt 7 ps 0.6 lc 4 title "rms_travel (mm)", \
     '' using c_v:c_tf axes x1y2 with linespoints lw 2 pt 5 ps 0.6 lc 6 title "rms_tire_force_ratio (right)"
unset multiplot
