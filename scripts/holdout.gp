# The held-out table of `ridefrf diagnose ... --holdout DATA --holdout-table FILE`:
# per output (one panel each) the record's own estimate of the road response
# (points), the model file's (dashed) and the fitted model's (solid), gain
# per metre of road on log-log axes.
#   gnuplot -e "in='holdout.tsv'; out='holdout.png'" scripts/holdout.gp
if (!exists("in") || !exists("out")) { print "usage: gnuplot -e \"in='holdout.tsv'; out='holdout.png'\" holdout.gp"; exit status 2 }
outs = system(sprintf("awk '!/^#/ && !seen[$2]++ {printf \"%%s \", $2}' '%s'", in))
no = words(outs)
if (no < 1) { print "holdout.gp: ", in, ": no rows"; exit status 1 }
rec = system(sprintf("sed -n '1s/.*held-out record \\([^,]*\\),.*/\\1/p' '%s' | sed 's|.*/||'", in))
fr = system(sprintf("awk '!/^#/ {if (!n++ || $1 < a) a = $1; if ($1 > b) b = $1} END {print a, b}' '%s'", in))
set xrange [0.9 * real(word(fr, 1)):1.1 * real(word(fr, 2))]
dir = system("dirname '" . ARG0 . "'")
pw = 900; ph = 360 * no; fs = 10
load dir . "/term.gp"
set multiplot layout no, 1 title sprintf("held-out record %s: estimate, model file, fitted", rec) noenhanced
set logscale xy
set grid
set key top right
set xlabel "frequency (Hz)"
do for [i = 1:no] {
    o = word(outs, i)
    set ylabel sprintf("|%s / zr|", o) noenhanced
    sel = sprintf("< awk '$2 == \"%s\"' '%s'", o, in)
    plot sel using 1:3 with points pt 7 ps 0.4 lc rgb "#1f77b4" title "estimate (record)", \
         sel using 1:5 with lines dt 2 lw 1.5 lc rgb "black" title "model file", \
         sel using 1:7 with lines lw 2 lc rgb "#d62728" title "fitted"
}
unset multiplot
