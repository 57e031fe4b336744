#!/bin/sh
# Checks the PNGs of `make plots` (scripts/plots.sh): every expected file
# exists, starts with the PNG signature 89 50 4E 47 0D 0A 1A 0A, has an IHDR
# chunk first with width and height >= MIN_PX, and is larger than MIN_BYTES
# (an empty gnuplot frame is about 3 kB). Does not run gnuplot itself: CI
# (.ci/run) runs `make plots` first. Not part of `make test` (gnuplot is not
# required there). Prints "N passed, M failed".
#     sh tests/plots.sh [BUILD [PLOTDIR]]
build=${1:-build}
dir=${2:-$build/plots}
MIN_BYTES=5000
MIN_PX=300
pass=0; fail=0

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
    hegazy2013_rig_cs700.png diagnose_friction_body.png"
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
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
