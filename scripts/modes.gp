# Modal frequencies from `ridefrf modes MODEL [--shapes]`: one bar per mode,
# natural frequency fn_hz (log axis, top) and damping ratio zeta (middle),
# each bar labelled with its value; with --shapes (bottom) every DOF's part
# in every mode: its share of the mode's kinetic energy (X_ke, a disc as
# large as it is, labelled in %), red where the DOF moves in phase with the
# dominant DOF, blue in antiphase (the sign of cos(phase - phase of the
# dominant)), so that wheel hop (both wheels of an axle in phase) and tramp
# (in antiphase) differ at a glance.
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
# the DOFs of the shape columns (X_amp X_phase_deg)
dofs = ""
do for [i = 1:words(cols)] {
    w = word(cols, i)
    if (strlen(w) > 4 && w[strlen(w) - 3:strlen(w)] eq "_amp") { dofs = dofs . (dofs eq "" ? "" : " ") . w[1:strlen(w) - 4] }
}
nd = (c_dom > 0 && col(word(dofs, 1) . "_ke") > 0) ? words(dofs) : 0
dof(j) = word(dofs, j)
ke(j) = column(col(dof(j) . "_ke"))
# +1 where DOF j moves in phase with the dominant DOF, -1 in antiphase
inphase(j) = cos(pi / 180 * (column(col(dof(j) . "_phase_deg")) - column(col(strcol(c_dom) . "_phase_deg")))) >= 0 ? 1 : -1
xlab(i) = sprintf("%d", i)

pw = 900; ph = nd > 0 ? 720 + 34 * nd : 750; fs = 11
load dir . "/term.gp"
set multiplot title ttl
set lmargin 12; set rmargin 4
set style fill solid 0.6 border -1
set boxwidth 0.6
set xrange [0.4:nm + 0.6]
set grid ytics mytics
set key top left
# panel heights (fractions of the image): frequency, damping, shapes
h_sh = nd > 0 ? (34.0 * nd + 90) / ph : 0
h_fn = (1 - h_sh - 0.05) * 0.55; h_z = 1 - h_sh - 0.05 - h_fn
set size 1, h_fn; set origin 0, h_sh + h_z
set logscale y
set format y "%g"
set yrange [0.3 * 1:*]
set ytics add ("0.5" 0.5, "2" 2, "5" 5, "20" 20, "50" 50, "200" 200)
set ylabel "natural frequency, Hz"
set xtics 1
set xlabel "mode"
plot in using c_m:c_fn:xticlabels(xlab(column(c_m))) with boxes lc 1 title "fn_hz = |lambda|/2 pi", \
     '' using c_m:(c_fd > 0 && column(c_fd) > 0 ? column(c_fd) : NaN) with points pt 7 ps 1.2 lc "black" title "fd_hz (damped)", \
     '' using c_m:c_fn:(sprintf("%.3g", column(c_fn))) with labels offset 0,0.8 notitle
unset logscale y
set size 1, h_z; set origin 0, h_sh
set format y "%g"
set yrange [0:1.15]
set ytics 0.2
set ylabel "damping ratio zeta"
set xlabel (nd > 0 ? "mode" : "mode (dominant DOF)")
xlab2(i) = c_dom > 0 && nd == 0 ? sprintf("%d\n%s", i, strcol(c_dom)) : sprintf("%d", i)
plot in using c_m:c_z:xticlabels(xlab2(column(c_m))) with boxes lc 2 title "zeta = -Re lambda/|lambda|", \
     '' using c_m:c_z:(sprintf("%.3f", column(c_z))) with labels offset 0,0.8 notitle
if (nd > 0) {
    set size 1, h_sh; set origin 0, 0
    set yrange [nd + 0.6:0.4] noreverse
    set ytics () ; do for [j = 1:nd] { set ytics add (dof(j) j) }
    unset grid
    set grid xtics
    set ylabel "DOF"
    set xlabel "mode: each DOF's share of the kinetic energy (red: in phase with the dominant DOF, blue: antiphase)"
    set key off
    set bmargin 3.5
    plot for [j = 1:nd] in using c_m:(j):(3.0 * sqrt(ke(j)) + 0.01):(inphase(j) > 0 ? 0xd62728 : 0x1f77b4) \
             with points pt 7 ps variable lc rgb variable notitle, \
         for [j = 1:nd] in using c_m:(j):(ke(j) >= 0.005 ? sprintf("%s%.0f%%", inphase(j) > 0 ? "+" : "-", 100 * ke(j)) : "") \
             with labels offset 2.8,0 font ",9" notitle
}
unset multiplot
