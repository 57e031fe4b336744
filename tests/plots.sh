#!/bin/sh
# Checks the plots of `make plots` (scripts/plots.sh). CI (.ci/run) runs
# `make plots` first; not part of `make test` (gnuplot is not required
# there). Prints "N passed, M failed".
#     sh tests/plots.sh [BUILD [PLOTDIR]]
#  1. Every expected PNG exists, starts with the PNG signature 89 50 4E 47 0D
#     0A 1A 0A, has an IHDR chunk first with width and height >= MIN_PX, and
#     is larger than MIN_BYTES (an empty gnuplot frame is about 3 kB).
#  2. Every PNG reads well: its recipe (PLOTDIR/plots.manifest) is rendered
#     again as SVG (svg=1, scripts/term.gp: the same layout, with every text
#     and its position) and tests/plotcheck.awk finds no text running off
#     the image, every axis with 3 to 15 tick labels that do not overlap and
#     an axis label, a title, and the texts this script expects of the plot
#     (the model, each output or DOF, the swept values with their units, the
#     speed mark's label).
#  3. The checks can fail: broken copies of the scripts (an axis with a tick
#     every 1 deg, a missing axis label, a title wider than the image, a
#     legend without units, a plot with one tick label) must each be reported.
build=${1:-build}
dir=${2:-$build/plots}
MIN_BYTES=5000
MIN_PX=300
pass=0; fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# the list is written out independently of scripts/plots.sh, so a plot that
# the driver silently stops making is a failure here
expected=""
for car in examples/*.car; do
    n=$(basename "$car" .car)
    expected="$expected bode_$n.png modes_$n.png"
done
expected="$expected hegazy2013_fig2a_zs.png hegazy2013_fig2b_zu.png hegazy2013_fig3a_ms.png
    hegazy2013_fig3b_mu.png faheem2006_fig5.png dualdamping2011_fig10a_ms.png dualdamping2011_fig10b_mu.png
    dualdamping2011_fig11a_ks.png dualdamping2011_fig11b_cs.png dualdamping2011_fig11b_cs_ct0.png
    tiwari2020_frf_25kmh.png tiwari2020_comfort_iso_C.png hegazy2013_rig_cs950.png
    hegazy2013_rig_cs700.png diagnose_friction_body.png fourposter_ksr_travel_rl.png comfort_psd_sedan_seat_iso_C.png
    comfort_psd_hatchback_seat_profile.png comfort_seat_sedan_iso_C.png comfort_seat_sedan_profile.png"
[ -f examples/hegazy2013/measured.tsv ] && expected="$expected diagnose_hegazy2013_measured.png"

# be32 FILE OFFSET: the big-endian 32-bit unsigned integer at OFFSET
be32() {
    od -An -tu1 -j "$2" -N4 "$1" | awk '{print (($1 * 256 + $2) * 256 + $3) * 256 + $4}'
}

check() {
    f=$dir/$1
    if [ ! -f "$f" ]; then echo "FAIL $1: missing"; return 1; fi
    sig=$(od -An -tx1 -N8 "$f" | tr -d ' \n')
    if [ "$sig" != "89504e470d0a1a0a" ]; then echo "FAIL $1: not a PNG (first bytes $sig)"; return 1; fi
    ihdr=$(od -An -c -j12 -N4 "$f" | tr -d ' \n')
    if [ "$ihdr" != "IHDR" ]; then echo "FAIL $1: no IHDR chunk first (got '$ihdr')"; return 1; fi
    size=$(wc -c <"$f" | tr -d ' ')
    w=$(be32 "$f" 16); h=$(be32 "$f" 20)
    if [ "$size" -le "$MIN_BYTES" ]; then echo "FAIL $1: $size bytes (want > $MIN_BYTES)"; return 1; fi
    if [ "$w" -lt "$MIN_PX" ] || [ "$h" -lt "$MIN_PX" ]; then echo "FAIL $1: ${w}x$h px (want >= $MIN_PX)"; return 1; fi
    echo "ok   $1: ${w}x$h px, $size bytes"
}

for p in $expected; do
    if check "$p"; then pass=$((pass + 1)); else fail=$((fail + 1)); fi
done
# every PNG in the directory was checked (none unexpected and unchecked)
for f in "$dir"/*.png; do
    [ -e "$f" ] || continue
    case " $(echo $expected) " in
        *" $(basename "$f") "*) ;;
        *) if check "$(basename "$f")"; then pass=$((pass + 1)); else fail=$((fail + 1)); fi ;;
    esac
done

# expect SCRIPT TABLE ASSIGNMENTS: the texts the plot must show, one a line,
# taken from the table by this test's own reading of it
expect() {
    es=$(basename "$1" .gp); et=$2; ea=$3
    sed -n 's/^# model: \(.*\) ([a-z]* car)$/\1/p' "$et" | head -1
    case $es in
        bode)  sed -n '/^# f_hz /{s/^# f_hz //;p;q}' "$et" | tr ' ' '\n' | sed -n 's/_mag$//p' ;;
        modes) sed -n '/^# mode fn_hz /{s/^# //;p;q}' "$et" | tr ' ' '\n' | sed -n 's/_amp$//p' ;;
        sweep)
            # each block's 'KEY = value' with the key's unit, value to 4 digits
            awk '/^# key units: / { n = split(substr($0, 15), u, /; */)
                                    for (i = 1; i <= n; i++) { split(u[i], kv, " "); un[kv[1]] = substr(u[i], length(kv[1]) + 2) } }
                 /^# [A-Za-z_,]+ = / { line = $0
                     while (match(line, /[A-Za-z_][A-Za-z_0-9]* = [-0-9.eE+]+/)) {
                         m = substr(line, RSTART, RLENGTH); line = substr(line, RSTART + RLENGTH)
                         split(m, kv, " = ")
                         printf "%s = %.4g%s\n", kv[1], kv[2] + 0, (un[kv[1]] != "" && un[kv[1]] != "1") ? " " un[kv[1]] : ""
                     } }' "$et" ;;
        comfort)
            echo "speed, m/s"; echo "speed, km/h"
            mark=$(echo "$ea" | sed -n 's/.*mark=\([0-9.e+-]*\).*/\1/p')
            [ -n "$mark" ] && awk -v v="$mark" 'BEGIN { printf "%.4g km/h\n", 3.6 * v }' ;;
        diagnose) sed -n 's/^# index [0-9]*: output \([^,]*\),.*/\1/p' "$et" | sort -u ;;
        fourposter)   # a panel per input of the chosen output: 'X under P'
            o=$(echo "$ea" | sed -n "s/.*output='\([^']*\)'.*/\1/p")
            sed -n "s/^# index [0-9]*: output $o, road_amp_m [^,]*, input \(.*\)/$o under \1/p" "$et" | sort -u ;;
        psd)
            # every mode inside the table's band, by number and dominant DOF
            echo "PSD, (m/s²)²/Hz"; echo "cumulative Wk RMS, m/s²"
            awk '/^# mode [0-9]+: / { n[++m] = $3; f[m] = $5; d[m] = $9; z[m] = $7 }
                 !/^#/ && NF { if (!lo) lo = $1; hi = $1 }
                 END { for (i = 1; i <= m; i++) if (f[i] >= lo && f[i] <= hi && z[i] < 1) { sub(/:$/, "", n[i]); print n[i] "  " d[i] "  " } }' "$et" ;;
        seat) echo "speed, m/s"; echo "speed, km/h"; echo "seat (seat_rms_acc_wk)"; echo "SEAT" ;;
    esac
}

# svgcheck NAME SCRIPT TABLE ASSIGNMENTS: render as SVG, run plotcheck
svgcheck() {
    sn=$1; ss=$2; st=$3; sa=$4
    expect "$ss" "$st" "$sa" >"$tmp/expect"
    : >"$tmp/check"
    if ! gnuplot -e "in='$st'; out='$tmp/p.svg'; svg=1; $sa" "$ss" 2>"$tmp/gperr" >/dev/null; then
        echo "FAIL $sn: gnuplot $ss (svg): $(head -c 300 "$tmp/gperr")"; return 1
    fi
    awk -v expect="$tmp/expect" -f tests/plotcheck.awk "$tmp/p.svg" >"$tmp/check"
    if [ -s "$tmp/check" ]; then sed "s/^FAIL /FAIL $sn: /" "$tmp/check"; return 1; fi
    echo "ok   $sn: reads well ($(wc -l <"$tmp/expect" | tr -d ' ') expected texts)"
}

if ! command -v gnuplot >/dev/null 2>&1; then
    echo "FAIL gnuplot not found: the plots cannot be read (apt-get install gnuplot-nox)"
    fail=$((fail + 1))
elif [ ! -s "$dir/plots.manifest" ]; then
    echo "FAIL $dir/plots.manifest: missing or empty (run make plots)"
    fail=$((fail + 1))
else
    for p in $expected; do
        grep -q "^[^|]*|[^|]*|$p|" "$dir/plots.manifest" ||
            { echo "FAIL $p: not in plots.manifest"; fail=$((fail + 1)); }
    done
    while IFS='|' read -r s d p a; do
        if svgcheck "$p" "scripts/$s.gp" "$dir/data/$d" "$a"; then pass=$((pass + 1)); else fail=$((fail + 1)); fi
    done <"$dir/plots.manifest"

    # the checks fail on broken scripts: copies of scripts/ in $tmp/broken,
    # each time with one file edited to have one defect of the kinds seen
    mkdir "$tmp/broken" || exit 1
    # must_fail NAME SCRIPT FILE SED-EDIT TABLE ASSIGNMENTS WANT: with FILE
    # (in scripts/) edited, SCRIPT renders and plotcheck reports WANT
    must_fail() {
        n=$1; s=$2; f=$3; e=$4; t=$5; a=$6; want=$7
        cp scripts/*.gp scripts/tabinfo.awk "$tmp/broken/"
        sed "$e" "scripts/$f" >"$tmp/broken/$f"
        if cmp -s "scripts/$f" "$tmp/broken/$f"; then
            echo "FAIL broken $n: the edit '$e' changed nothing in scripts/$f"; fail=$((fail + 1)); return
        fi
        svgcheck "broken $n" "$tmp/broken/$s.gp" "$t" "$a" >"$tmp/bout"
        # (plotcheck's own report, not svgcheck's, which names the case)
        if grep -q "^FAIL .*$want" "$tmp/check"; then
            echo "ok   broken $n: reported ($(grep -m1 "$want" "$tmp/check" | cut -c1-140))"; pass=$((pass + 1))
        else
            echo "FAIL broken $n: not reported as '$want': $(head -c 300 "$tmp/bout")"; fail=$((fail + 1))
        fi
    }
    frf=$dir/data/tiwari2020_frf_25kmh.dat
    cmf=$dir/data/tiwari2020_comfort_iso_C.dat
    must_fail "phase ticks every 1 deg" bode bode.gp 's/^    set ytics 90$/    set ytics 1/' \
        "$frf" "" "tick labels (want 3 to 15)"
    must_fail "phase ticks overlap" bode bode.gp 's/^    set ytics 90$/    set ytics 10/' \
        "$frf" "" "overlap"
    must_fail "phase without tick labels" bode bode.gp 's/^    set ytics ph_step$/    set ytics (ph_step)/' \
        "$dir/data/frf_sedan_full.dat" "" "no y axis tick labels"
    must_fail "no phase axis label" bode bode.gp 's/^    set ylabel "phase (wrapped), deg"/    unset ylabel/' \
        "$frf" "" "no axis label"
    must_fail "title wider than the image" comfort comfort.gp 's/-v wrap=%d/-v wrap=%d0/' \
        "$cmf" "mark=6.94444444444" "runs off the image"
    must_fail "speed mark without a label" comfort comfort.gp 's/^    set label 5 .*//' \
        "$cmf" "mark=6.94444444444" "expected text '25 km/h'"
    must_fail "legend without units" sweep tabinfo.awk 's/withunits(short(t))/short(t)/' \
        "$dir/data/hegazy2013_fig2.dat" "output='zu'" "expected text 'cs = 339.4 N s/m'"
    must_fail "one tick label" diagnose diagnose.gp 's/^if (f_hi \/ f_lo < 10) {/if (0) {/' \
        "$dir/data/diagnose_hegazy2013.tab" "" "1 tick labels"
    must_fail "modes without each DOF" modes modes.gp 's/^nd = (c_dom > 0 \&\& .*/nd = 0/' \
        "$dir/data/modes_sedan_full.dat" "" "expected text 'zu_fr'"
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
