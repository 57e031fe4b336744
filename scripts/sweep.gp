# A family of curves from a `ridefrf sweep` table: one curve per block
# (gnuplot index), titled by the block's '# KEY = value' header line.
#   gnuplot -e "in='sweep.dat'; out='sweep.png'" scripts/sweep.gp
# Optional:
#   output='zu'    which output to draw (default: the first in the table)
#   db=1           Bode form: magnitude in dB over the unwrapped phase
#                  (default: |H| alone, one panel)
#   logy=0         |H| on a linear axis (single-panel form; default log,
#                  which shows the body and the wheel-hop peaks alike)
#   ttl='title'    (default: the table's model line and the output)
#   fmin=, fmax=   frequency range, Hz (default: the table's)
#   ymax=          upper end of the |H| axis (single-panel form)
# Frequency is on a log axis. Units come from the table's '# units:' line,
# those of the swept keys in the legend from its '# key units:' line.
if (!exists("in") || !exists("out")) { print "usage: gnuplot -e \"in='sweep.dat'; out='sweep.png'\" sweep.gp"; exit status 2 }
dir = system("dirname '" . ARG0 . "'")
info(w, extra) = system(sprintf("awk -v what=%s %s -f '%s/tabinfo.awk' '%s'", w, extra, dir, in))
cols = info("cols", "")
if (words(cols) < 3 || word(cols, 1) ne "f_hz") { print "sweep.gp: ", in, ": no 'f_hz X_mag X_phase_deg' column line"; exit status 1 }
if (!exists("output")) { output = substr(word(cols, 2), 1, strlen(word(cols, 2)) - 4) }
mc = 0
do for [i = 2:words(cols)] { if (word(cols, i) eq output . "_mag") { mc = i } }
if (mc == 0) { print "sweep.gp: ", in, ": no column ", output, "_mag"; exit status 1 }
titles = info("titles", "")
nb = words(titles)
if (nb < 1) { print "sweep.gp: ", in, ": no '# KEY = value' blocks"; exit status 1 }
u = info("unit", "-v col=" . output . "_mag")
ov = info("overrides", "")
if (!exists("ttl")) { ttl = info("meta", "-v key=model") . (ov ne "" ? ", with " . ov : "") . "\n" . output . ", input " . info("meta", "-v key=input") }
if (!exists("db")) { db = 0 }
unwrap(p) = ($0 == 0) ? (uw_off = 0, uw_last = p) : \
    (uw_v = p + uw_off, \
     uw_v - uw_last > 180 ? (uw_off = uw_off - 360, uw_v = uw_v - 360) : \
     (uw_last - uw_v > 180 ? (uw_off = uw_off + 360, uw_v = uw_v + 360) : 0), \
     uw_last = uw_v)

pw = 1000; ph = db ? 800 : 600; fs = 11
load dir . "/term.gp"
set logscale x
set format x "%g"
set xtics add ("0.2" 0.2, "0.5" 0.5, "2" 2, "5" 5, "20" 20, "50" 50)
set mxtics 10
set grid xtics mxtics ytics
if (exists("fmin") && exists("fmax")) { set xrange [fmin:fmax] } else { set autoscale xfix }
set key outside right top
# room for the longest block title in the key
maxlen = 0
do for [b = 1:nb] { if (strlen(word(titles, b)) > maxlen) { maxlen = strlen(word(titles, b)) } }
set rmargin (maxlen + 8 > 20 ? maxlen + 8 : 20)
set lmargin 10
if (db) {
    set multiplot layout 2,1 title ttl
    set ylabel sprintf("|%s|, dB re 1 %s", output, u)
    plot for [b = 0:nb - 1] in index b using 1:(20 * log10(column(mc))) with lines lw 2 title word(titles, b + 1)
    set ylabel sprintf("%s phase, deg", output)
    set xlabel "frequency, Hz"
    # ticks every 45, 90 or 180 deg as the span asks (at most 9 of them)
    ph_lo = 1e300; ph_hi = -1e300
    do for [b = 0:nb - 1] {
        stats in index b using (unwrap(column(mc + 1))) nooutput
        if (STATS_min < ph_lo) { ph_lo = STATS_min }
        if (STATS_max > ph_hi) { ph_hi = STATS_max }
    }
    ph_step = (ph_hi - ph_lo) <= 360 ? 45 : (ph_hi - ph_lo) <= 720 ? 90 : 180
    set ytics ph_step
    plot for [b = 0:nb - 1] in index b using 1:(unwrap(column(mc + 1))) with lines lw 2 title word(titles, b + 1)
    unset multiplot
} else {
    set title ttl
    set xlabel "frequency, Hz"
    set ylabel sprintf("|%s|, %s", output, u)
    if (!exists("logy") || logy) { set logscale y; set format y "%g" } else { set yrange [0:*] }
    if (exists("ymax")) { set yrange [*:ymax] }
    plot for [b = 0:nb - 1] in index b using 1:(column(mc)) with lines lw 2 title word(titles, b + 1)
}
