#!/bin/sh
# The Hegazy & Sharaf (2013) rig on the virtual rig with the paper's
# equivalent soft damper table: 25 mm sine road, lambda = 1.85 m, at the
# paper's test frequencies. Prints the sprung/unsprung RMS accelerations two
# ways: fundamental amp/sqrt(2), and the true RMS of the simulated signal
# over the measured cycles (fundamental + harmonics), next to the paper's
# simulated ("theoretical") values. Run from the repository root:
#     sh examples/hegazy2013/run.sh [build] [soft|hard]
build=${1:-build}
table=${2:-soft}
bin="$build/ridefrf"
dir=examples/hegazy2013
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '%-8s %-6s %8s %10s %10s %10s\n' output f_hz "v_kmh" rms_fund rms_true paper
for row in "zs_acc 1.85 1.49" "zs_acc 2.9 1.50" "zu_acc 1.38 1.29" "zu_acc 1.85 2.31"; do
    set -- $row
    out=$1; f=$2; paper=$3
    "$bin" rig examples/hegazy2013_rig.car --damper-table "$dir/$table.tsv" --amps 0.025 \
        --freqs "$f" --outputs "$out" --timeseries "$tmp/ts" >"$tmp/m" || exit 1
    fund=$(grep -v '^#' "$tmp/m" | awk '{printf "%.4f", $4 / sqrt(2)}')
    col=5; [ "$out" = zu_acc ] && col=6
    true_rms=$(grep -v '^#' "$tmp/ts" | awk -v c=$col '{s += $c * $c; n++} END {printf "%.4f", sqrt(s / n)}')
    kmh=$(awk -v f="$f" 'BEGIN {printf "%.2f", f * 1.85 * 3.6}')
    printf '%-8s %-6s %8s %10s %10s %10s\n' "$out" "$f" "$kmh" "$fund" "$true_rms" "$paper"
done
