# Which mode drives comfort, from `ridefrf comfort MODEL --road R --speed V --psd`:
# (top) the ISO 2631-1 Wk-weighted vertical acceleration PSD at the CG, and at
# the body point (--at) and on the seat when the table has them, with the CG's
# unweighted PSD dashed; (bottom) the cumulative Wk RMS from the band's lower
# end, which climbs where the energy is. A dotted line marks every mode
# ('# mode' lines) by its number; beside the lower panel each mode's dominant
# DOF, frequency and the share of the comfort RMS² (seat's, else point's,
# else CG's) in the band nearest it on a log frequency axis
# (scripts/tabinfo.awk what=modeshare).
#   gnuplot -e "in='psd.dat'; out='psd.png'" scripts/psd.gp
# Optional: ttl='title' (default: the table's model, road and speed lines).
if (!exists("in") || !exists("out")) { print "usage: gnuplot -e \"in='psd.dat'; out='psd.png'\" psd.gp"; exit status 2 }
dir = system("dirname '" . ARG0 . "'")
info(w, extra) = system(sprintf("awk -v what=%s %s -f '%s/tabinfo.awk' '%s'", w, extra, dir, in))
cols = info("cols", "")
col(n) = sum [i = 1:words(cols)] (word(cols, i) eq n ? i : 0)
c_f = col("f_hz"); c_a = col("acc_psd"); c_wk = col("acc_wk_psd"); c_cum = col("acc_wk_cum_rms")
c_pwk = col("point_acc_wk_psd"); c_pcum = col("point_acc_wk_cum_rms")
c_swk = col("seat_acc_wk_psd"); c_scum = col("seat_acc_wk_cum_rms")
if (c_f == 0 || c_wk == 0 || c_cum == 0) { print "psd.gp: ", in, ": not a comfort --psd table (need f_hz acc_wk_psd acc_wk_cum_rms columns)"; exit status 1 }
ov = info("overrides", "")
pw = 1100; ph = 900; fs = 11
wrapw = int(pw / (0.8 * fs))
spd = system(sprintf("sed -n 's/^# speed: \\([^ ;]*\\) m\\/s.*/\\1/p' '%s'", in))
if (!exists("ttl")) { ttl = info("meta", "-v key=model") . (ov ne "" ? ", with " . ov : "") . \
    sprintf(", at %.4g m/s = %.4g km/h\n", real(spd), 3.6 * real(spd)) . \
    system(sprintf("awk -v what=meta -v key=road -v wrap=%d -f '%s/tabinfo.awk' '%s' | sed '1s/^/road: /'", wrapw - 6, dir, in)) }
# the modes and their shares of the comfort RMS²
who = c_swk > 0 ? "seat" : c_pwk > 0 ? "point" : "CG"
share = info("modeshare", "-v col=" . (c_swk > 0 ? "seat_acc_wk_psd" : c_pwk > 0 ? "point_acc_wk_psd" : "acc_wk_psd"))
nmode = words(share) / 4
mnum(k) = word(share, 4 * k - 3)
mfn(k) = real(word(share, 4 * k - 2))
mdom(k) = word(share, 4 * k - 1)
mshare(k) = real(word(share, 4 * k))
stats in using c_f nooutput
f_lo = STATS_min; f_hi = STATS_max

load dir . "/term.gp"
set multiplot layout 2,1 title ttl
set logscale x
set format x "%g"
set xtics add ("0.5" 0.5, "2" 2, "5" 5, "20" 20, "50" 50)
set mxtics 10
set xrange [f_lo:f_hi]
set grid xtics mxtics ytics
set key outside right top
set lmargin 11; set rmargin 34
do for [k = 1:nmode] {
    set arrow k from mfn(k), graph 0 to mfn(k), graph 1 nohead dt 3 lw 1.2 lc "gray30"
}
# the mode numbers at the top of the upper panel (alternating heights: close
# modes such as the four wheel hops do not collide); the list in the lower
# panel's margin
do for [k = 1:nmode] {
    set label k mnum(k) at mfn(k), graph (k % 2 ? 0.96 : 0.90) center front font ",9"
}
# the y range: four decades below the highest weighted PSD
stats in using c_wk nooutput
y_hi = STATS_max
if (c_pwk > 0) { stats in using c_pwk nooutput; y_hi = STATS_max > y_hi ? STATS_max : y_hi }
if (c_swk > 0) { stats in using c_swk nooutput; y_hi = STATS_max > y_hi ? STATS_max : y_hi }
set yrange [y_hi * 1e-4:y_hi * 3]
set logscale y
set format y "%g"
set ylabel "PSD, (m/s²)²/Hz"
plot in using c_f:c_wk with lines lw 2 lc 1 title "CG, Wk weighted", \
     (c_pwk > 0 ? in : NaN) using c_f:c_pwk with lines lw 2 lc 2 title "body point, Wk weighted", \
     (c_swk > 0 ? in : NaN) using c_f:c_swk with lines lw 2.5 lc 7 title "seat, Wk weighted", \
     in using c_f:c_a with lines lw 1 dt 2 lc 1 title "CG, unweighted", \
     NaN with lines dt 3 lc "gray30" title "modes (numbered)"
unset label
set label 100 sprintf("mode, dominant DOF, fn: share of the\n%s Wk RMS² in the band nearest it", who) \
    at graph 1.04, graph 0.72 left front font ",9"
do for [k = 1:nmode] {
    set label k sprintf("%s  %s  %.3g Hz: %.0f%%", mnum(k), mdom(k), mfn(k), 100 * mshare(k)) \
        at graph 1.04, graph (0.6 - 0.065 * k) left front font ",9"
}
unset logscale y
set yrange [0:*]
set ylabel "cumulative Wk RMS, m/s²"
set key outside right top
set xlabel "frequency, Hz"
plot in using c_f:c_cum with lines lw 2 lc 1 title "CG", \
     (c_pcum > 0 ? in : NaN) using c_f:c_pcum with lines lw 2 lc 2 title "body point", \
     (c_scum > 0 ? in : NaN) using c_f:c_scum with lines lw 2.5 lc 7 title "seat"
unset multiplot
