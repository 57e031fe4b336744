#!/bin/sh
# Run every test program and shell test; print one total "N passed, M failed".
build=${1:-build}
total_p=0; total_f=0
for t in "$build"/tests/test_* tests/cli_*.sh; do
    [ -e "$t" ] || continue
    case "$t" in *.sh) cmd="sh $t $build";; *) cmd="$t";; esac
    out=$($cmd 2>&1); rc=$?
    line=$(printf '%s\n' "$out" | grep -E '^[0-9]+ passed, [0-9]+ failed$' | tail -1)
    p=$(printf '%s' "$line" | sed -n 's/^\([0-9]*\) passed.*/\1/p')
    f=$(printf '%s' "$line" | sed -n 's/.*passed, \([0-9]*\) failed$/\1/p')
    [ -n "$p" ] || { p=0; f=1; }
    [ $rc -ne 0 ] && [ "$f" -eq 0 ] && f=1
    if [ "$f" -ne 0 ]; then printf '%s\n' "$out" | grep -v -E '^[0-9]+ passed' | tail -20; fi
    printf '%-40s %s\n' "$(basename "$t")" "${line:-crashed (exit $rc)}"
    total_p=$((total_p + p)); total_f=$((total_f + f))
done
echo "$total_p passed, $total_f failed"
[ "$total_f" -eq 0 ]
