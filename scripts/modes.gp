# Modal frequencies from `ridefrf modes MODEL [--shapes]`: one bar per mode,
# natural frequency fn_hz (log axis, top) and damping ratio zeta (bottom),
# each bar labelled with its value; with --shapes the dominant DOF names the
# mode under the axis.
#   gnuplot -e "in='modes.dat'; out='modes.png'" scripts/modes.gp
# Optional: ttl='title' (default: the table's model line).
if (!exists("in") || !exists("out")) { print "usage: gnuplot -e \"in='modes.dat'; out='modes.png'\" modes.gp"; exit status 2 }
dir = system("dirname '" . ARG0 . "'")
info(w, extra) = system(sprintf("awk -v what=%s %s -f '%s/tabinfo.awk' '%s'", w, extra, dir, in))
cols = info("cols", "")
col(n) = sum [i = 1:words(cols)] (word(cols, i) eq n ? i : 0)
c_m = col("mode"); c_fn = col("fn_hz"); c_fd = col("fd_hz"); c_z = col("zeta"); c_dom = col("dominant")
if (c_m == 0 || c_fn == 0 || c_z == 0) { print "modes.gp: ", in, ": no 'mode fn_hz fd_hz zeta' column line"; exit status 1 }
ov = info("overrides", "")
if (!exists("ttl")) { ttl = "modes of " . info("meta", "-v key=model") . (ov ne "" ? ", with " . ov : "") }
stats in using c_m nooutput
nm = STATS_records
xlab(i) = c_dom > 0 ? sprintf("%d\n%s", i, strcol(c_dom)) : sprintf("%d", i)

set terminal pngcairo noenhanced size 900,750 font "Sans,11"
set output out
set multiplot layout 2,1 title ttl
set lmargin 12; set rmargin 4
set style fill solid 0.6 border -1
set boxwidth 0.6
set xrange [0.4:nm + 0.6]
set grid ytics mytics
set key top left
set logscale y
set format y "%g"
set yrange [0.3 * 1:*]
set ylabel "natural frequency, Hz"
set xtics 1
plot in using c_m:c_fn:xticlabels(xlab(column(c_m))) with boxes lc 1 title "fn_hz = |lambda|/2 pi", \
     '' using c_m:(c_fd > 0 && column(c_fd) > 0 ? column(c_fd) : NaN) with points pt 7 ps 1.2 lc "black" title "fd_hz (damped)", \
     '' using c_m:c_fn:(sprintf("%.3g", column(c_fn))) with labels offset 0,0.8 notitle
unset logscale y
set format y "%g"
set yrange [0:1.15]
set ylabel "damping ratio zeta"
set xlabel "mode (dominant DOF)" offset 0,-0.6
set bmargin 5
plot in using c_m:c_z:xticlabels(xlab(column(c_m))) with boxes lc 2 title "zeta = -Re lambda/|lambda|", \
     '' using c_m:c_z:(sprintf("%.3f", column(c_z))) with labels offset 0,0.8 notitle
unset multiplot
