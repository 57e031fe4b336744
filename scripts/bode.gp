# Bode plot of a `ridefrf frf` table: magnitude in dB (20 log10 |H|) over
# phase in degrees, log frequency axis, one curve per output. The phase is
# unwrapped along each curve, with ticks every 45, 90 or 180 deg; when the
# unwrapped phase spans more than 1080 deg (a road input's wheelbase delay
# adds -360 deg per V/(a+b) Hz) it is drawn wrapped to (-180, 180] as dots
# instead, so that the suspension's own phase stays readable.
#   gnuplot -e "in='frf.dat'; out='frf.png'" scripts/bode.gp
# Optional: ttl='title' (default: the table's model and input lines),
#           fmin=, fmax= (Hz; default: the table's range).
# Columns are found by name from the table's column line (f_hz, X_mag,
# X_phase_deg), units from its '# units:' line.
if (!exists("in") || !exists("out")) { print "usage: gnuplot -e \"in='frf.dat'; out='frf.png'\" bode.gp"; exit status 2 }
info(w, extra) = system(sprintf("awk -v what=%s %s -f '%s/tabinfo.awk' '%s'", w, extra, dir, in))
dir = system("dirname '" . ARG0 . "'")
cols = info("cols", "")
if (words(cols) < 3 || word(cols, 1) ne "f_hz") { print "bode.gp: ", in, ": no 'f_hz X_mag X_phase_deg' column line"; exit status 1 }
nout = (words(cols) - 1) / 2
name(i) = substr(word(cols, 2 * i), 1, strlen(word(cols, 2 * i)) - 4)
array unit[nout]
do for [i = 1:nout] { unit[i] = info("unit", "-v col=" . word(cols, 2 * i)) }
ov = info("overrides", "")
if (!exists("ttl")) { ttl = info("meta", "-v key=model") . (ov ne "" ? ", with " . ov : "") . "\ninput: " . info("meta", "-v key=input") }

# Phase unwrapped along each curve (the table's phase is in (-180, 180]):
# a jump of more than 180 deg between rows is taken as a wrap.
unwrap(p) = ($0 == 0) ? (uw_off = 0, uw_last = p) : \
    (uw_v = p + uw_off, \
     uw_v - uw_last > 180 ? (uw_off = uw_off - 360, uw_v = uw_v - 360) : \
     (uw_last - uw_v > 180 ? (uw_off = uw_off + 360, uw_v = uw_v + 360) : 0), \
     uw_last = uw_v)

# the unwrapped phase's span over every curve
ph_lo = 1e300; ph_hi = -1e300
do for [i = 1:nout] {
    stats in using (unwrap(column(2 * i + 1))) nooutput
    if (STATS_min < ph_lo) { ph_lo = STATS_min }
    if (STATS_max > ph_hi) { ph_hi = STATS_max }
}
ph_span = ph_hi - ph_lo
wrapped = ph_span > 1080

pw = 1000; ph = 800; fs = 11
load dir . "/term.gp"
set multiplot layout 2,1 title ttl
set logscale x
set format x "%g"
set xtics add ("0.2" 0.2, "0.5" 0.5, "2" 2, "5" 5, "20" 20, "50" 50)
set grid xtics mxtics ytics
set mxtics 10
if (exists("fmin") && exists("fmax")) { set xrange [fmin:fmax] } else { set autoscale xfix }
set key outside right top
set lmargin 10; set rmargin 26
set ylabel "|H|, dB (20 log10)"
unset xlabel
plot for [i = 1:nout] in using 1:(20 * log10(column(2 * i))) with lines lw 2 title sprintf("%s (%s)", name(i), unit[i])
set xlabel "frequency, Hz"
if (wrapped) {
    set ylabel "phase (wrapped), deg"
    set yrange [-180:180]
    set ytics 90
    plot for [i = 1:nout] in using 1:(column(2 * i + 1)) with points pt 7 ps 0.3 title name(i)
} else {
    set ylabel "phase, deg"
    ph_step = ph_span <= 360 ? 45 : ph_span <= 720 ? 90 : 180
    set ytics ph_step
    set autoscale y
    plot for [i = 1:nout] in using 1:(unwrap(column(2 * i + 1))) with lines lw 2 title name(i)
}
unset multiplot
