#!/bin/bash
# Run every test program and shell test, JOBS at a time (default: the number
# of cores; the slow diagnosis suite first), then report each in a fixed order
# and one total "N passed, M failed" (", K skipped" added when K > 0: a test
# that cannot run a check prints "skipped: reason" and counts it).
build=${1:-build}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# files the tests leave in the tree (they must write under $TMPDIR only):
# the untracked files that appear during the run outside the build
# directories (edits to tracked files while it runs are the developer's)
tree_state() {
    git status --porcelain --untracked-files=all 2>/dev/null | grep '^?? ' |
        grep -v -E "^\?\? (build[^/]*|$build)/" | sort
}
git rev-parse --is-inside-work-tree >/dev/null 2>&1 && tree_before=$(tree_state) && have_git=1
tests=()
for t in "$build"/tests/test_diagnose "$build"/tests/test_* tests/cli_*.sh tests/headers.sh tests/shared.sh; do
    case "$t" in *.d) continue;; esac
    [ -e "$t" ] || continue
    case " ${tests[*]} " in *" $t "*) continue;; esac
    tests+=("$t")
done
run_one() {   # test, output file
    case "$1" in *.sh) sh "$1" "$build";; *) "$1";; esac >"$2" 2>&1
    echo $? >"$2.rc"
}
i=0
for t in "${tests[@]}"; do
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
    run_one "$t" "$tmp/$i" &
    i=$((i + 1))
done
wait
summary='^[0-9]+ passed, [0-9]+ failed(, [0-9]+ skipped)?$'
total_p=0; total_f=0; total_k=0; i=0
for t in "${tests[@]}"; do
    out="$tmp/$i"; rc=$(cat "$out.rc"); i=$((i + 1))
    line=$(grep -E "$summary" "$out" | tail -1)
    p=$(printf '%s' "$line" | sed -n 's/^\([0-9]*\) passed.*/\1/p')
    f=$(printf '%s' "$line" | sed -n 's/.*passed, \([0-9]*\) failed.*/\1/p')
    k=$(printf '%s' "$line" | sed -n 's/.*failed, \([0-9]*\) skipped$/\1/p')
    [ -n "$p" ] || { p=0; f=1; }
    [ -n "$k" ] || k=0
    [ "$rc" -ne 0 ] && [ "$f" -eq 0 ] && f=1
    if [ "$f" -ne 0 ]; then grep -v -E '^[0-9]+ passed' "$out" | tail -20
    elif [ "$k" -ne 0 ]; then grep '^skipped: ' "$out"; fi
    printf '%-40s %s\n' "$(basename "$t")" "${line:-crashed (exit $rc)}"
    total_p=$((total_p + p)); total_f=$((total_f + f)); total_k=$((total_k + k))
done
if [ -n "$have_git" ]; then
    new=$(comm -13 <(printf '%s\n' "$tree_before") <(tree_state) | grep -v '^$')
    if [ -z "$new" ]; then total_p=$((total_p + 1))
    else total_f=$((total_f + 1)); printf 'written into the tree (not under $TMPDIR):\n%s\n' "$new"; fi
else total_k=$((total_k + 1)); echo "skipped: not a git work tree: files written into the tree not checked"; fi
if [ "$total_k" -gt 0 ]; then echo "$total_p passed, $total_f failed, $total_k skipped"
else echo "$total_p passed, $total_f failed"; fi
[ "$total_f" -eq 0 ]
