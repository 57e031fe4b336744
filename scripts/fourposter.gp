# The table of `ridefrf diagnose CAR MEASURED --table FILE` for a half or full
# car on a four-poster rig: one panel per pad input (heave, pitch, roll, warp,
# a wheel alone) for one output, the measured gain amp / road_amp_m (points,
# one colour per pad amplitude), the bare model's (dashed, black: linear, one
# curve) and the fitted model's (solid), on log-log axes over the measured
# frequencies. Phases are not drawn.
#   gnuplot -e "in='diag.tab'; out='fp.png'; output='travel_rl'" scripts/fourposter.gp
# Optional: output='X' (default: the table's first output), ttl='title'.
if (!exists("in") || !exists("out")) { print "usage: gnuplot -e \"in='diag.tab'; out='fp.png'[; output='X']\" fourposter.gp"; exit status 2 }
dir = system("dirname '" . ARG0 . "'")
info(w, extra) = system(sprintf("awk -v what=%s %s -f '%s/tabinfo.awk' '%s'", w, extra, dir, in))
cols = info("cols", "")
col(n) = sum [i = 1:words(cols)] (word(cols, i) eq n ? i : 0)
c_f = col("f_hz"); c_m = col("measured_amp"); c_b = col("bare_amp"); c_x = col("fitted_amp")
if (c_f == 0 || c_m == 0 || c_b == 0 || c_x == 0) { print "fourposter.gp: ", in, ": no 'f_hz measured_amp ... bare_amp ... fitted_amp' column line"; exit status 1 }
blocks = info("fpdiag", "")
nb = words(blocks) / 3
if (nb < 1) { print "fourposter.gp: ", in, ": no '# index N: output X, road_amp_m A, input P' blocks"; exit status 1 }
bout(b) = word(blocks, 3 * b + 1)
bamp(b) = real(word(blocks, 3 * b + 2))
bin(b) = word(blocks, 3 * b + 3)
if (!exists("output")) { output = bout(0) }
# the inputs that drive this output, in table order
ins = ""
do for [b = 0:nb - 1] { if (bout(b) eq output && strstrt(" " . ins . " ", " " . bin(b) . " ") == 0) { ins = ins . (ins eq "" ? "" : " ") . bin(b) } }
ni = words(ins)
if (ni < 1) { print "fourposter.gp: ", in, ": no blocks of output '", output, "'"; exit status 1 }
amps = ""
do for [b = 0:nb - 1] { if (strstrt(" " . amps . " ", " " . word(blocks, 3 * b + 2) . " ") == 0) { amps = amps . (amps eq "" ? "" : " ") . word(blocks, 3 * b + 2) } }
arank(b) = sum [j = 1:words(amps)] (word(amps, j) eq word(blocks, 3 * b + 2) ? j : 0)
# the bare model is linear: drawn once per (output, input)
firstof(b) = (sum [j = 0:b] (bout(j) eq bout(b) && bin(j) eq bin(b) ? 1 : 0)) == 1
effect = system(sprintf("sed -n '1s/.*effect //p' '%s'", in))
if (!exists("ttl")) { ttl = output . " on the four-poster: measured, bare model and fitted model (effect " . effect . ")" }
unit(o) = (o[strlen(o) - 3:strlen(o)] eq "_acc") ? "(m/s²)/m" : ((o[1:5] eq "pitch" || o[1:4] eq "roll") ? "rad/m" : ((o[1:10] eq "tire_force") ? "N/m" : "m/m"))
amptxt(a) = sprintf("%g mm", 1000 * a)

rows = (ni + 1) / 2
ncol = ni > 1 ? 2 : 1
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
do for [k = 1:ni] {
    p = word(ins, k)
    set title sprintf("%s under %s", output, p)
    set ylabel sprintf("|%s| / pad amplitude, %s", output, unit(output))
    sel(b) = bout(b) eq output && bin(b) eq p
    plot for [b = 0:nb - 1] in index b using c_f:(sel(b) ? column(c_m) / bamp(b) : NaN) \
             with points pt 7 ps 0.8 lc arank(b) title (sel(b) ? "measured, " . amptxt(bamp(b)) : ""), \
         for [b = 0:nb - 1] in index b using c_f:(sel(b) ? column(c_x) / bamp(b) : NaN) \
             with lines lw 2 lc arank(b) title (sel(b) ? "fitted " . effect . ", " . amptxt(bamp(b)) : ""), \
         for [b = 0:nb - 1] in index b using c_f:(sel(b) && firstof(b) ? column(c_b) / bamp(b) : NaN) \
             with lines dt 2 lw 1.5 lc "black" title (sel(b) && firstof(b) ? "bare model (linear)" : "")
}
unset multiplot
