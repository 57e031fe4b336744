#!/bin/sh
# diagnose -j N: the rig runs of the fits on N threads, the report (text,
# --table and --json) byte-identical to one thread on every practice case,
# the compound one and records included; progress only on a terminal; -j errors. Kept
# out of cli_diagnose.sh, which CI also runs under valgrind: these are full
# diagnoses with the virtual rig (seconds each natively).
. tests/lib.sh
limit=300
cases=tests/data/cases

# same "J..." DIAGNOSE-ARGS...: stdout (and the --table file, always
# $tmp/t) of -j 1 and of each -j J equal byte for byte, nothing on stderr;
# J "env" is RIDEFRF_THREADS=2 without -j
same() {
    js=$1; shift
    rm -f "$tmp/t"
    "$bin" diagnose "$@" -j 1 >"$tmp/s1" 2>"$tmp/e1" || { bad "-j 1: $* -> $(cat "$tmp/e1")"; return; }
    [ -e "$tmp/t" ] && mv "$tmp/t" "$tmp/t1" || printf '' >"$tmp/t1"
    for j in $js; do
        if [ "$j" = env ]; then RIDEFRF_THREADS=2 "$bin" diagnose "$@" >"$tmp/sj" 2>"$tmp/ej"
        else "$bin" diagnose "$@" -j "$j" >"$tmp/sj" 2>"$tmp/ej"; fi ||
            { bad "-j $j: $* -> $(cat "$tmp/ej")"; continue; }
        [ -e "$tmp/t" ] || printf '' >"$tmp/t"
        cmp -s "$tmp/s1" "$tmp/sj" && cmp -s "$tmp/t1" "$tmp/t" && [ ! -s "$tmp/e1" ] &&
            [ ! -s "$tmp/ej" ] && ok || bad "-j $j differs from -j 1: $*"
    done
}
# the compound case in full (text with --table, and JSON): the pair is found
c=$cases/compound_friction_cs
same 2 $c/model.car $c/measured.tsv --table "$tmp/t"
grep -q '^  effects: friction_body F = .*; param_cs cs = ' "$tmp/s1" && ok || bad "compound: no pair found"
same env $c/model.car $c/measured.tsv --json
# the top-level params and params_sigma are the first term's of effects
for key in params params_sigma; do
    awk -v k="\"$key\": {" 'index($0, k) { n++; on = 1; next }
        on && /}/ { on = 0 } on { sub(/^ +/, ""); print > (FILENAME "." n) }' "$tmp/s1"
    [ -s "$tmp/s1.1" ] && cmp -s "$tmp/s1.1" "$tmp/s1.2" && ok ||
        bad "compound JSON: top-level $key differs from effects[0]'s"
    rm -f "$tmp"/s1.*
done
# a single effect and the bare model
c=$cases/friction_body
same "2 3" $c/model.car $c/measured.tsv --table "$tmp/t"
for name in tire_damping none; do same 2 $cases/$name/model.car $cases/$name/measured.tsv --json; done

# a four-poster case with a nonlinear corner effect: the rig runs of its
# predictions on threads
h=examples/hatchback_half.car
"$bin" rig $h --effect friction_susp_r:F=40 --noise 0.01,0.5 --grid log:0.8:8:6 \
    --amps 0.003,0.006 >"$tmp/fp.tsv" && ok || bad "four-poster rig run"
same 2 $h "$tmp/fp.tsv" --table "$tmp/t"
grep -q '^effect: friction_susp_r F = ' "$tmp/s1" && ok || bad "four-poster: friction_susp_r not found"
# the records route: the linear fit's candidates and the nonlinear search on
# the pool (the lab rig's chirps with a held-out record; a record with
# suspension friction, one 12 s chirp through the rig)
c=$cases/labrig_chirp
same "2 env" $c/model.car $c/rec_a.ts $c/rec_b.ts --holdout $c/rec_c.ts --json
awk 'BEGIN {print "# t zr"; for (k = 0; k < 2400; k++) {t = k / 200;
     printf "%.6f %.9g\n", t, 0.008 * (t < 1 ? t : 1) * sin(6.2831853 * (0.5 * t + 0.6 * t * t))}}' >"$tmp/in.ts"
"$bin" rig examples/rmit_quarter.car --series "$tmp/in.ts" --effect friction_susp:F=150 \
    --outputs zs_acc,travel --noise 0.005 >"$tmp/fr.ts" && ok || bad "rig --series"
same 2 examples/rmit_quarter.car "$tmp/fr.ts" --mode record

# progress on a terminal (util-linux script gives stderr one), none in a pipe
c=$cases/tire_damping
if command -v script >/dev/null 2>&1; then
    timeout 120 script -qefc "$bin diagnose $c/model.car $c/measured.tsv -j 2 >/dev/null" \
        "$tmp/tty" >/dev/null 2>&1 </dev/null
    grep -q 'ridefrf diagnose: 13/17 param_kt' "$tmp/tty" && grep -q 'ridefrf diagnose: 17/17' "$tmp/tty" &&
        ok || bad "no progress on a terminal: $(tr '\r' '\n' <"$tmp/tty" | tail -3)"
    timeout 300 script -qefc "$bin diagnose $h $tmp/fp.tsv -j 2 >/dev/null" \
        "$tmp/tty" >/dev/null 2>&1 </dev/null
    grep -q 'ridefrf diagnose: 1/[0-9]* param_' "$tmp/tty" &&
        grep -q 'ridefrf diagnose: [0-9]*/[0-9]* friction_susp_r' "$tmp/tty" &&
        ok || bad "four-poster: no progress on a terminal: $(tr '\r' '\n' <"$tmp/tty" | tail -3)"
    # records of any excitation: one step per stage
    l=$cases/labrig_chirp
    timeout 300 script -qefc "$bin diagnose $l/model.car $l/rec_a.ts $l/rec_b.ts --holdout $l/rec_c.ts >/dev/null" \
        "$tmp/tty" >/dev/null 2>&1 </dev/null
    grep -q 'ridefrf diagnose: 1/6 model updating' "$tmp/tty" &&
        grep -q 'ridefrf diagnose: 4/6 held-out record' "$tmp/tty" &&
        grep -q 'ridefrf diagnose: 6/6' "$tmp/tty" &&
        ok || bad "records: no progress on a terminal: $(tr '\r' '\n' <"$tmp/tty" | tail -3)"
else
    bad "script (util-linux) missing: progress on a terminal not checked"
fi

expect_error "-j '0': must be a whole number from 1 to 256" diagnose $c/model.car $c/measured.tsv -j 0
expect_error "-j 'x': must be a whole number" diagnose $c/model.car $c/measured.tsv -j x
RIDEFRF_THREADS=many expect_error "RIDEFRF_THREADS 'many': must be a whole number" diagnose $c/model.car $c/measured.tsv

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
