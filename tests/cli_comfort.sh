#!/bin/sh
# CLI tests for `ridefrf comfort` (doc/interface.md §7): key:value and JSON forms,
# speed sweeps, agreement with `frf` for sine roads, every usage error.
. tests/lib.sh

# run args...: status 0, something on stdout, nothing on stderr
run() {
    "$bin" "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
    [ $rc -eq 0 ] && [ -s "$tmp/out" ] && [ ! -s "$tmp/err" ] && ok ||
        bad "exit $rc: $* -> $(cat "$tmp/err")"
}
have_python=0
command -v python3 >/dev/null 2>&1 && have_python=1
json_ok() {   # stdin parses as JSON (skipped without python3)
    [ $have_python -eq 1 ] || { cat >/dev/null; ok; return; }
    python3 -c 'import json,sys; json.load(sys.stdin)' && ok || bad "JSON does not parse: $1"
}

q=examples/hegazy2013_rig.car; h=examples/hatchback_half.car; f=examples/sedan_full.car
iso_keys='speed_mps rms_acc rms_acc_wk rms_acc_g band iso2631 rms_travel rms_tire_force_ratio rms_wheel_acc'
sine_keys='speed_mps rms_acc rms_acc_wk rms_acc_g band iso2631 rms_travel rms_tire_force_ratio f_excitation_hz rms_wheel_acc'

run comfort --help
grep -q '0.5-80 Hz' "$tmp/out" && grep -q 'Simpson' "$tmp/out" && grep -q '0.1%' "$tmp/out" &&
    ok || bad "help states range, grid and accuracy"

# key:value form: exactly the keys, in order, for every model and road kind
for m in $q $h $f; do
    for road in iso8608:C sine:amp=0.01,wavelength=3; do
        run comfort $m --road $road --speed 6.9444
        keys=$(sed 's/:.*//' "$tmp/out" | tr '\n' ' ' | sed 's/ $//')
        case $road in iso*) want=$iso_keys;; *) want=$sine_keys;; esac
        [ $m = $f ] && want="$want tracks"
        [ "$keys" = "$want" ] && ok || bad "keys for $m $road: '$keys'"
        grep -Eq '^band: (smooth|medium|rough)$' "$tmp/out" && ok || bad "band value $m $road"
        grep -Eq '^iso2631: (not uncomfortable|a little uncomfortable|fairly uncomfortable|uncomfortable|very uncomfortable|extremely uncomfortable)$' \
            "$tmp/out" && ok || bad "iso2631 value $m $road"
        # numbers with 12 significant digits
        grep '^rms_acc: ' "$tmp/out" | awk '{ s = $2; sub(/e.*/, "", s); gsub(/[-.]/, "", s); sub(/^0+/, "", s); exit length(s) != 12 }' &&
            ok || bad "12 digits $m $road: $(grep '^rms_acc: ' "$tmp/out")"
        "$bin" comfort $m --road $road --speed 6.9444 --json >"$tmp/j" && json_ok "$m $road" <"$tmp/j"
        # the JSON holds the same keys and values
        if [ $have_python -eq 1 ]; then
            python3 - "$tmp/out" "$tmp/j" <<'EOF' && ok || bad "JSON != key:value for $m $road"
import json, sys
kv = [l.rstrip("\n").split(": ", 1) for l in open(sys.argv[1])]
js = json.load(open(sys.argv[2]))
assert list(js) == [k for k, _ in kv], (list(js), kv)
for k, v in kv:
    if isinstance(js[k], str): assert js[k] == v, (k, v, js[k])
    else: assert abs(js[k] - float(v)) <= 1e-12 * abs(float(v)), (k, v, js[k])
EOF
        fi
    done
done
grep -q '^tracks: identical$' "$tmp/out" && ok || bad "full car states identical tracks"

# sine road: rms_acc = |H| A / sqrt(2) with |H| from frf at f = V/L
"$bin" comfort $q --road sine:amp=0.025,wavelength=1.85 --speed 3.4225 >"$tmp/kv"
"$bin" frf $q --outputs zs_acc,zu_acc --grid lin:1.85:2:2 | grep -v '^#' | head -1 >"$tmp/fr"
awk -v a="$(sed -n 's/^rms_acc: //p' "$tmp/kv")" -v w="$(sed -n 's/^rms_wheel_acc: //p' "$tmp/kv")" \
    '{ x = $2 * 0.025 / sqrt(2); y = $4 * 0.025 / sqrt(2); d = (a - x) / x; e = (w - y) / y
       exit (d > 1e-9 || d < -1e-9 || e > 1e-9 || e < -1e-9) }' "$tmp/fr" && ok || bad "sine rms != frf"
grep -qx 'f_excitation_hz: 1.85' "$tmp/kv" && ok || bad "f_excitation_hz = V/L"

# speed sweep: header, one row per speed, every key a column, single tokens
run comfort $h --road iso8608:B --speed 2.5:10:16
grep -v '^#' "$tmp/out" | awk 'NF != 9 { e = 1 } END { exit e || NR != 16 }' && ok || bad "sweep rows/columns"
grep '^#' "$tmp/out" | tail -1 | grep -qx "# $iso_keys" && ok || bad "sweep column names"
grep -v '^#' "$tmp/out" | head -1 | awk '{ exit $1 != 2.5 }' && grep -v '^#' "$tmp/out" | tail -1 | awk '{ exit $1 != 10 }' &&
    ok || bad "sweep ends exact"
grep -q '^# units: speed_mps m/s' "$tmp/out" && ok || bad "sweep units"
grep -v '^#' "$tmp/out" | awk '$5 !~ /^(smooth|medium|rough)$/ || $6 !~ /^[a-z_]+$/ { e = 1 } END { exit e }' &&
    ok || bad "sweep label tokens"
# a sweep row equals the single-speed result
"$bin" comfort $h --road iso8608:B --speed 5 >"$tmp/one"
grep -v '^#' "$tmp/out" | awk '$1 == 5' >"$tmp/row"
[ "$(awk '{ print $2 }' "$tmp/row")" = "$(sed -n 's/^rms_acc: //p' "$tmp/one")" ] && ok || bad "sweep row != single"
run comfort $f --road sine:amp=0.01,wavelength=4 --speed 5,10,15
grep -v '^#' "$tmp/out" | awk 'NF != 10 { e = 1 } END { exit e || NR != 3 }' && ok || bad "list sweep rows"
grep -q 'left and right tracks identical' "$tmp/out" && ok || bad "full-car header"
grep -v '^#' "$tmp/out" | awk '{ d = $9 - $1 / 4; exit (d > 1e-12 || d < -1e-12) }' && ok || bad "sweep f_excitation"
"$bin" comfort $q --road iso8608:D --speed 2.5:10:4 --json >"$tmp/j" && json_ok "sweep" <"$tmp/j"
if [ $have_python -eq 1 ]; then
    python3 -c 'import json,sys; a = json.load(sys.stdin); assert isinstance(a, list) and len(a) == 4 and a[3]["speed_mps"] == 10' <"$tmp/j" &&
        ok || bad "JSON sweep is an array of 4 objects"
fi
run comfort $q --road iso8608:A --speed 4,8 --format csv
head -1 "$tmp/out" | grep -qx "$(echo $iso_keys | tr ' ' ',')" && ok || bad "csv header"
[ "$(wc -l <"$tmp/out")" -eq 3 ] && ok || bad "csv rows"
# -s overrides apply
[ "$("$bin" comfort $q --road iso8608:C --speed 5 -s cs=700 | head -2)" != "$("$bin" comfort $q --road iso8608:C --speed 5 | head -2)" ] &&
    ok || bad "override has effect"

# an undamped model: values printed, a warning on stderr, exit 0
"$bin" comfort $q --road iso8608:C --speed 5 -s cs=0 >"$tmp/out" 2>"$tmp/err" && [ -s "$tmp/out" ] &&
    grep -q 'warning: 1 of 1 speeds: iteration did not converge' "$tmp/err" && ok || bad "undamped warning"

# errors: exit 2, message on stderr, nothing on stdout
expect_error "--road ROAD is required" comfort $q --speed 5
expect_error "--speed V (m/s) is required" comfort $q --road iso8608:C
expect_error "unknown ISO 8608 class 'I'" comfort $q --road iso8608:I --speed 5
expect_error "missing 'wavelength'" comfort $q --road sine:amp=0.01 --speed 5
expect_error "unknown road kind" comfort $q --road bump:1 --speed 5
expect_error "must be a number > 0" comfort $q --road iso8608:C --speed 0
expect_error "must be a number > 0" comfort $q --road iso8608:C --speed -3
expect_error "must be a number > 0" comfort $q --road iso8608:C --speed fast
expect_error "must be a number > 0" comfort $q --road iso8608:C --speed inf
expect_error "must be a number > 0" comfort $q --road iso8608:C --speed 5,0
expect_error "trailing comma" comfort $q --road iso8608:C --speed 5,
expect_error "empty item" comfort $q --road iso8608:C --speed 5,,6
expect_error "COUNT must be a whole number from 2" comfort $q --road iso8608:C --speed 1:10:1
expect_error "COUNT must be a whole number from 2" comfort $q --road iso8608:C --speed 1:10:2.5
expect_error "COUNT must be a whole number from 2" comfort $q --road iso8608:C --speed 1:10:100000
expect_error "START must be a number > 0" comfort $q --road iso8608:C --speed 0:10:5
expect_error "STOP must be a number > 0" comfort $q --road iso8608:C --speed 1:x:5
expect_error "expected START:STOP:COUNT" comfort $q --road iso8608:C --speed 1:10
expect_error "expected START:STOP:COUNT" comfort $q --road iso8608:C --speed 1:2:3:4
expect_error "option --speed needs a value" comfort $q --road iso8608:C --speed
expect_error "unknown option '--sped' (did you mean '--speed'?)" comfort $q --road iso8608:C --sped 5
expect_error "no MODEL file given" comfort --road iso8608:C --speed 5
expect_error "cannot open" comfort "$tmp/none.car" --road iso8608:C --speed 5
expect_error "must be > 0 (got -5) (after -s overrides)" comfort $q --road iso8608:C --speed 5 -s ms=-5
expect_error "--json and --format csv exclude each other" comfort $q --road iso8608:C --speed 5 --json --format csv

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
