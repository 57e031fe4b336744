# The table of `ridefrf diagnose MODEL MEASURED --table FILE`: per block
# (one per output and road amplitude, gnuplot index) the measured amplitude
# (points), the bare model's (dashed, black: linear, so one curve for every
# amplitude) and the fitted model's (solid), as gain amp / road_amp_m on
# log-log axes over the measured frequencies, one panel per output, one
# colour per road amplitude. Phases are not drawn.
#   gnuplot -e "in='diag.tab'; out='diag.png'" scripts/diagnose.gp
# Optional: ttl='title' (default: the table's first line, with the effect).
if (!exists("in") || !exists("out")) { print "usage: gnuplot -e \"in='diag.tab'; out='diag.png'\" diagnose.gp"; exit status 2 }
dir = system("dirname '" . ARG0 . "'")
info(w, extra) = system(sprintf("awk -v what=%s %s -f '%s/tabinfo.awk' '%s'", w, extra, dir, in))
cols = info("cols", "")
col(n) = sum [i = 1:words(cols)] (word(cols, i) eq n ? i : 0)
c_f = col("f_hz"); c_m = col("measured_amp"); c_b = col("bare_amp"); c_x = col("fitted_amp")
if (c_f == 0 || c_m == 0 || c_b == 0 || c_x == 0) { print "diagnose.gp: ", in, ": no 'f_hz measured_amp ... bare_amp ... fitted_amp' column line"; exit status 1 }
blocks = info("diag", "")
nb = words(blocks) / 2
if (nb < 1) { print "diagnose.gp: ", in, ": no '# index N: output X, road_amp_m A' blocks"; exit status 1 }
bout(b) = word(blocks, 2 * b + 1)
bamp(b) = real(word(blocks, 2 * b + 2))
# the distinct outputs, in table order
outs = ""
do for [b = 0:nb - 1] { if (strstrt(" " . outs . " ", " " . bout(b) . " ") == 0) { outs = outs . (outs eq "" ? "" : " ") . bout(b) } }
no = words(outs)
amps = ""
do for [b = 0:nb - 1] { if (strstrt(" " . amps . " ", " " . word(blocks, 2 * b + 2) . " ") == 0) { amps = amps . (amps eq "" ? "" : " ") . word(blocks, 2 * b + 2) } }
arank(b) = sum [j = 1:words(amps)] (word(amps, j) eq word(blocks, 2 * b + 2) ? j : 0)
# the bare model is linear: its gain is the same at every amplitude, drawn once
firstof(b) = (sum [j = 0:b] (bout(j) eq bout(b) ? 1 : 0)) == 1
effect = system(sprintf("sed -n '1s/.*effect //p' '%s'", in))
if (!exists("ttl")) { ttl = "diagnose: measured, bare model and fitted model (effect " . effect . ")" }
unit(o) = (o[strlen(o) - 3:strlen(o)] eq "_acc") ? "(m/s²)/m" : ((o eq "tire_force") ? "N/m" : "m/m")
amptxt(a) = sprintf("%g mm", 1000 * a)

rows = (no + 1) / 2
ncol = no > 1 ? 2 : 1
# the frequency axis spans the data (a tenth of an octave beyond each end)
stats in using c_f nooutput
f_lo = STATS_min / 2 ** 0.1; f_hi = STATS_max * 2 ** 0.1
pw = ncol == 2 ? 1300 : 800; ph = rows * 420 + 60; fs = 10
load dir . "/term.gp"
set multiplot layout rows,ncol title ttl
set logscale xy
set format x "%g"
set format y "%g"
set xtics add ("0.2" 0.2, "0.5" 0.5, "2" 2, "5" 5, "20" 20, "50" 50)
set xrange [f_lo:f_hi]
# less than a decade: ticks at 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 x 10^k (at least three)
if (f_hi / f_lo < 10) {
    array mant[10] = [1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8]
    do for [k = floor(log10(f_lo)):ceil(log10(f_hi))] { do for [m = 1:10] {
        t = mant[m] * 10.0 ** k
        if (t >= f_lo && t <= f_hi) { set xtics add (sprintf("%g", t) t) }
    } }
}
set mxtics 10
set grid xtics mxtics ytics
set key top left font "Sans,8" spacing 0.9
set xlabel "frequency, Hz"
do for [k = 1:no] {
    o = word(outs, k)
    set title o
    set ylabel sprintf("|%s| / road amplitude, %s", o, unit(o))
    plot for [b = 0:nb - 1] in index b using c_f:(bout(b) eq o ? column(c_m) / bamp(b) : NaN) \
             with points pt 7 ps 0.8 lc arank(b) title (bout(b) eq o ? "measured, " . amptxt(bamp(b)) : ""), \
         for [b = 0:nb - 1] in index b using c_f:(bout(b) eq o ? column(c_x) / bamp(b) : NaN) \
             with lines lw 2 lc arank(b) title (bout(b) eq o ? "fitted " . effect . ", " . amptxt(bamp(b)) : ""), \
         for [b = 0:nb - 1] in index b using c_f:(bout(b) eq o && firstof(b) ? column(c_b) / bamp(b) : NaN) \
             with lines dt 2 lw 1.5 lc "black" title (bout(b) eq o && firstof(b) ? "bare model (linear)" : "")
}
unset multiplot
