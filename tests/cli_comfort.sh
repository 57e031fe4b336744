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
json_ok() {   # stdin parses as JSON (a counted skip without python3)
    [ $have_python -eq 1 ] || { cat >/dev/null; skipped "python3 missing: JSON of $1 not parsed"; return; }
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
        [ $m != $q ] && want="$want rms_pitch_acc_we rms_roll_acc_we vtv"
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
        else skipped "python3 missing: JSON of $m $road not compared with key:value"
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
grep -v '^#' "$tmp/out" | awk 'NF != 12 { e = 1 } END { exit e || NR != 16 }' && ok || bad "sweep rows/columns"
grep '^#' "$tmp/out" | tail -1 | grep -qx "# $iso_keys rms_pitch_acc_we rms_roll_acc_we vtv" && ok || bad "sweep column names"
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
grep -v '^#' "$tmp/out" | awk 'NF != 13 { e = 1 } END { exit e || NR != 3 }' && ok || bad "list sweep rows"
grep -q 'left and right tracks identical' "$tmp/out" && ok || bad "full-car header"
grep -v '^#' "$tmp/out" | awk '{ d = $9 - $1 / 4; exit (d > 1e-12 || d < -1e-12) }' && ok || bad "sweep f_excitation"
"$bin" comfort $q --road iso8608:D --speed 2.5:10:4 --json >"$tmp/j" && json_ok "sweep" <"$tmp/j"
if [ $have_python -eq 1 ]; then
    python3 -c 'import json,sys; a = json.load(sys.stdin); assert isinstance(a, list) and len(a) == 4 and a[3]["speed_mps"] == 10' <"$tmp/j" &&
        ok || bad "JSON sweep is an array of 4 objects"
else skipped "python3 missing: JSON sweep array not checked"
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

# ---- comfort where people sit (doc/interface.md) --------------------------------
kv() { sed -n "s/^$1: //p" "$tmp/out"; }
# --at 0,0 is the CG: the point keys equal rms_acc, rms_acc_wk, iso2631
for m in $h $f; do
    run comfort $m --road iso8608:C --speed 23.85 --at 0,0
    [ "$(kv point_rms_acc)" = "$(kv rms_acc)" ] && [ "$(kv point_rms_acc_wk)" = "$(kv rms_acc_wk)" ] &&
        [ "$(kv point_iso2631)" = "$(kv iso2631)" ] && ok || bad "--at 0,0 != CG on $m"
    "$bin" comfort $m --road iso8608:C --speed 23.85 >"$tmp/cg"
    grep -v '^point_' "$tmp/out" | cmp -s - "$tmp/cg" && ok || bad "--at changes the other keys on $m"
done
# a seat on a rigid cushion moves with the body point below it (relative
# (2 pi 80)^2 m/k = 5e-5 at the top of the band)
run comfort $f --road iso8608:D --speed 20 --at 0.4,0.35 -s seat_m=80 -s seat_k=4e11 -s seat_c=2e5 \
    -s seat_x=0.4 -s seat_y=0.35
awk -v s="$(kv seat_rms_acc_wk)" -v p="$(kv point_rms_acc_wk)" -v a="$(kv seat_rms_acc)" -v b="$(kv point_rms_acc)" \
    'BEGIN { d1 = s - p; d2 = a - b; if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2; exit !(d1 < 5e-5 * p && d2 < 5e-5 * b && p > 0) }' &&
    ok || bad "rigid seat != body point: $(kv seat_rms_acc_wk) vs $(kv point_rms_acc_wk)"
[ "$(kv seat_iso2631)" = "$(kv point_iso2631)" ] && ok || bad "seat label != point label"
# vtv = sqrt(seat_wk^2 + (0.4 P)^2 + (0.63 R)^2)
awk -v v="$(kv vtv)" -v a="$(kv seat_rms_acc_wk)" -v p="$(kv rms_pitch_acc_we)" -v r="$(kv rms_roll_acc_we)" \
    'BEGIN { w = sqrt(a * a + 0.16 * p * p + 0.3969 * r * r); d = v - w; if (d < 0) d = -d; exit !(d < 1e-11 * w) }' &&
    ok || bad "vtv formula"
# a soft seat isolates above its mode and shows in frf, modes, sweep
run frf $f -s seat_m=80 -s seat_k=60000 -s seat_c=1200 --input road --speed 20 --outputs seat,seat_acc,seat_travel
grep -q '^# f_hz seat_mag seat_phase_deg seat_acc_mag seat_acc_phase_deg seat_travel_mag seat_travel_phase_deg$' "$tmp/out" &&
    ok || bad "frf seat columns"
run modes $f -s seat_m=80 -s seat_k=60000 -s seat_c=1200
[ "$(grep -vc '^#' "$tmp/out")" -eq 8 ] && ok || bad "8 modes with a seat"
run sweep $h -s seat_m=80 -s seat_k=60000 -s seat_c=1200 --param seat_k=40000,80000 --outputs seat_acc --grid log:1:10:3 --speed 20
[ "$(grep -c '^# seat_k = ' "$tmp/out")" -eq 2 ] && ok || bad "sweep over seat_k"
# a symmetric car on independent tracks rolls, on identical tracks it does not
run comfort $f --road iso8608:C --speed 20
[ "$(kv rms_roll_acc_we)" = "0" ] && ok || bad "identical tracks roll: $(kv rms_roll_acc_we)"
a1=$(kv rms_acc)
run comfort $f --road iso8608:C --speed 20 --track-coherence 0
awk -v r="$(kv rms_roll_acc_we)" 'BEGIN { exit !(r > 0.1) }' && ok || bad "independent tracks do not roll"
grep -q '^tracks: independent$' "$tmp/out" && grep -q '^track_coherence: 0$' "$tmp/out" && ok || bad "tracks key"
awk -v a="$(kv rms_acc)" -v b="$a1" 'BEGIN { d = a * a / (b * b) - 0.5; if (d < 0) d = -d; exit !(d < 1e-4) }' &&
    ok || bad "heave of independent tracks is half the power"
run comfort $f --road iso8608:C --speed 20 --track-coherence 1
[ "$(kv rms_acc)" = "$a1" ] && ok || bad "--track-coherence 1 != default"
# errors
expect_error "--at needs a half or full car" comfort $q --road iso8608:C --speed 5 --at 0.3,0
expect_error "a half car has no lateral offset" comfort $h --road iso8608:C --speed 5 --at 0.3,0.2
expect_error "expected X,Y" comfort $f --road iso8608:C --speed 5 --at 0.3,x
expect_error "expected X,Y" comfort $f --road iso8608:C --speed 5 --at nan
expect_error "--at '150': expected X,Y, numbers in m from the CG (x forward, y left), at most 100 m" comfort $f --road iso8608:C --speed 5 --at 150
expect_error "must be a number from 0" comfort $f --road iso8608:C --speed 5 --track-coherence 1.5
expect_error "must be a number from 0" comfort $f --road iso8608:C --speed 5 --track-coherence -0.1
expect_error "must be a number from 0" comfort $f --road iso8608:C --speed 5 --track-coherence nan
expect_error "tracks need a full car" comfort $h --road iso8608:C --speed 5 --track-coherence 0.5
expect_error "coherence applies to random roads" comfort $f --road sine:amp=0.01,wavelength=3 --speed 5 --track-coherence 0.5
expect_error "key 'seat_c': required with seat_m" comfort $f --road iso8608:C --speed 5 -s seat_m=80 -s seat_k=6e4

# ---- measured profiles --------------------------------------------------------
awk 'BEGIN { pi = 3.14159265358979; print "# a test profile"; print "# x z"
             for (j = 0; j < 4096; j++) { x = j * 0.1
                 printf "%.1f %.8g\n", x, 0.005 * sin(2 * pi * x / 8) + 0.002 * sin(2 * pi * x / 1.7) } }' >"$tmp/p1.txt"
awk 'NR <= 1 { next } NR == 2 { print "# x z_left z_right"; next }
     { r = $2; if (substr(r, 1, 1) == "-") r = substr(r, 2); else r = "-" r; print $1, $2, r }' "$tmp/p1.txt" >"$tmp/p2.txt"
"$bin" comfort $f --road profile:"$tmp/p1.txt" --speed 20 >"$tmp/out" 2>"$tmp/err"
[ $? -eq 0 ] && grep -Eq '^iso8608_class: [A-H]$' "$tmp/out" && grep -q '^iso8608_gd_n0: ' "$tmp/out" &&
    grep -q '^f_lo_hz: ' "$tmp/out" && grep -q '^tracks: identical$' "$tmp/out" && ok || bad "profile keys"
grep -q 'the RMS covers' "$tmp/err" && ok || bad "profile band warning"
"$bin" comfort $f --road profile:"$tmp/p2.txt" --speed 20 >"$tmp/out" 2>/dev/null
grep -q '^tracks: measured$' "$tmp/out" && awk -F': ' '$1 == "rms_roll_acc_we" { exit !($2 > 0) }' "$tmp/out" &&
    ok || bad "two opposite tracks roll the car"
# the half car drives the mean of two tracks: opposite tracks cancel
"$bin" comfort $h --road profile:"$tmp/p2.txt" --speed 20 >"$tmp/out" 2>/dev/null
awk -F': ' '$1 == "rms_acc" { exit !($2 < 1e-12) }' "$tmp/out" && ok || bad "half car on opposite tracks"
"$bin" comfort $h --road profile:"$tmp/p1.txt" --speed 10:30:3 --format csv >"$tmp/out" 2>/dev/null
[ "$(wc -l <"$tmp/out")" -eq 4 ] && head -1 "$tmp/out" | grep -q ',iso8608_class,iso8608_gd_n0,' && ok || bad "profile csv"
# malformed profiles: exit 2, file and line, nothing on stdout
printf '# x z\n0 0\n0.1 nan\n' >"$tmp/nan.txt"
printf '# x z\n0 0\n0.2 0\n0.1 0\n' >"$tmp/dec.txt"
printf '# x z\n0 0.001\n' >"$tmp/one.txt"
printf '# x z_left_mm z_right_m\n0 1 0.001\n' >"$tmp/mixed.txt"
printf '# x zz\n0 1\n' >"$tmp/hdr.txt"
expect_error "$tmp/nan.txt:3: column 'z': " comfort $f --road profile:"$tmp/nan.txt" --speed 20
expect_error "$tmp/dec.txt:4: distance 0.1 m is not greater than 0.2 m on line 3" comfort $f --road profile:"$tmp/dec.txt" --speed 20
expect_error "$tmp/one.txt: one point" comfort $f --road profile:"$tmp/one.txt" --speed 20
expect_error "$tmp/mixed.txt:1: columns 'z_left_mm' and 'z_right_m': mixed units" comfort $f --road profile:"$tmp/mixed.txt" --speed 20
expect_error "$tmp/hdr.txt:1: column 'zz': unknown column (did you mean 'z'?)" comfort $f --road profile:"$tmp/hdr.txt" --speed 20
expect_error "$tmp/none.txt: cannot open" comfort $f --road profile:"$tmp/none.txt" --speed 20
expect_error "profile:FILE needs a file name" comfort $f --road profile: --speed 20
expect_error "outside 0.5-80 Hz" comfort $f --road profile:"$tmp/p1.txt" --speed 0.01
expect_error "the profile's two tracks give their own coherence" comfort $f --road profile:"$tmp/p2.txt" --speed 20 --track-coherence 0.5

# --- comfort --psd: the integrands; their integral is the comfort key -------
# (the table's own cumulative column and an awk trapezoid of the PSD column
# both end within 0.1 % of the key; the keys are Simpson on an adaptive grid)
seat="-s seat_m=60 -s seat_k=38000 -s seat_c=900 -s seat_x=-0.1 -s seat_y=0.37"
for args in "$h --road iso8608:C --speed 13.9" "$q --road iso8608:B --speed 25" \
            "$f --road iso8608:D --speed 8 --at 0.5,0.4 --track-coherence 0.3 $seat" \
            "$f --road profile:$tmp/p2.txt --speed 20 $seat"; do
    # shellcheck disable=SC2086
    "$bin" comfort $args --psd >"$tmp/psd" 2>/dev/null && "$bin" comfort $args >"$tmp/keys" 2>/dev/null || bad "--psd runs: $args"
    for k in acc_wk point_acc_wk seat_acc_wk; do
        want=$(sed -n "s/^$([ $k = acc_wk ] && echo rms_acc_wk || echo ${k%_acc_wk}_rms_acc_wk): //p" "$tmp/keys")
        [ -n "$want" ] || continue
        awk -v k="$k" -v want="$want" '/^# f_hz / { for (i = 2; i <= NF; i++) { if ($i == k "_psd") c = i - 1; if ($i == k "_cum_rms") cc = i - 1 } next }
            /^#/ { next }
            { if (n++) s += 0.5 * ($c + pc) * ($1 - pf); pc = $c; pf = $1; last = $cc }
            END { r1 = sqrt(s) / want - 1; r2 = last / want - 1; exit !(c && cc && r1 * r1 < 1e-6 && r2 * r2 < 1e-6 && n == 600) }' "$tmp/psd" &&
            ok || bad "--psd $k integrates to the key $want: $args"
    done
done
grep -q '^# mode 1: fn_hz .* dominant z$' "$tmp/psd" && ok || bad "--psd mode lines"
"$bin" comfort $q --road iso8608:C --speed 10 --psd --grid lin:1:2:3 --format csv >"$tmp/psd"
[ "$(wc -l <"$tmp/psd")" -eq 4 ] && head -1 "$tmp/psd" | grep -qx 'f_hz,road_psd,acc_psd,acc_wk_psd,acc_wk_cum_rms,travel_psd,tire_force_psd,wheel_acc_psd' &&
    ok || bad "--psd --grid --format csv"
expect_error "--psd needs one speed" comfort $q --road iso8608:C --speed 5:10:2 --psd
expect_error "--psd: a sine road has a line spectrum" comfort $q --road sine:amp=0.01,wavelength=3 --speed 5 --psd
expect_error "--grid goes with --psd" comfort $q --road iso8608:C --speed 5 --grid log:1:10:5
expect_error "--grid 'log:0.1:10:5': outside the band 0.5-80 Hz" comfort $q --road iso8608:C --speed 5 --psd --grid log:0.1:10:5
expect_error "--psd writes a table" comfort $q --road iso8608:C --speed 5 --psd --json
expect_error "unknown option '--psdd' (did you mean '--psd'?)" comfort $q --road iso8608:C --speed 5 --psdd

# --- examples/road_class_c.txt is what scripts/road_profile.awk makes -------
# (its 'made by' line is the generator's defaults; the first 2 m again from a
# short run, data rows alike byte for byte), and it fits class C, two tracks
p=examples/road_class_c.txt
grep -qx '# made by: awk -v gd=0.000256 -v len=1640 -v dx=0.1 -v nmin=0.01 -v nmax=4.9 -v nc=0.15 -v ppd=200 -v seed=8608 -f scripts/road_profile.awk' $p &&
    awk -f scripts/road_profile.awk | sed -n 4p | grep -q '^# made by: .* -v len=1640 ' && ok || bad "road_class_c.txt: generator and defaults"
awk -v len=2 -f scripts/road_profile.awk | grep -v '^#' >"$tmp/short"
grep -v '^#' $p | head -21 | cmp -s - "$tmp/short" && [ "$(wc -l <"$tmp/short")" -eq 21 ] && ok || bad "road_class_c.txt: rows as the generator makes them"
[ "$(grep -vc '^#' $p)" -eq 16401 ] && ok || bad "road_class_c.txt: 1640 m every 0.1 m"
"$bin" comfort examples/sedan_full_seat.car --road profile:$p --speed 20 >"$tmp/out" 2>"$tmp/err"
grep -qx 'iso8608_class: C' "$tmp/out" && grep -qx 'tracks: measured' "$tmp/out" &&
    awk -F': ' '$1 == "iso8608_gd_n0" { exit !($2 > 0.95 * 256e-6 && $2 < 1.05 * 256e-6) }' "$tmp/out" &&
    grep -q '^seat_rms_acc_wk: ' "$tmp/out" && ok || bad "road_class_c.txt: class C, Gd(n0) within 5 %, seat keys"

summary
