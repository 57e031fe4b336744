#!/bin/sh
# CLI tests of diagnose on records of any excitation: the laboratory rig's
# chirps with an actuator force wired backwards (an independent simulator's
# data, tests/data/cases/labrig_chirp), the JSON keys of doc/interface.md, the
# held-out table and series, and every refusal (exit 2, message, empty stdout).
. tests/lib.sh

c=tests/data/cases/labrig_chirp
"$bin" diagnose $c/model.car $c/rec_a.ts $c/rec_b.ts --holdout $c/rec_c.ts --json \
    --holdout-table "$tmp/ht" --holdout-series "$tmp/hs" >"$tmp/j" 2>"$tmp/e" && ok || bad "labrig run: $(cat "$tmp/e")"
for k in gap_before_db gap_after_db heldout_gap_before_db heldout_gap_after_db gap effect params \
         ranking effects unsure at_bound holdout; do
    grep -q "\"$k\":" "$tmp/j" && ok || bad "JSON key $k"
done
# the three findings within 5 %: ks 1600, kt 3400, actuator_gain -1
param() { tr -d '\n ' <"$tmp/j" | sed -n "s/.*\"effects\":\[\(.*\)\],\"ranking\".*/\1/p" |
          sed -n "s/.*\"effect\":\"$1\",\"params\":{\"$2\":\([-0-9.e+]*\)}.*/\1/p"; }
within() { awk -v g="$1" -v w="$2" 'BEGIN {d = g - w; if (d < 0) d = -d; s = w < 0 ? -w : w; exit !(g != "" && d <= 0.05 * s)}'; }
within "$(param param_ks ks)" 1600 && ok || bad "ks $(param param_ks ks)"
within "$(param param_kt kt)" 3400 && ok || bad "kt $(param param_kt kt)"
within "$(param param_actuator_gain actuator_gain)" -1 && ok || bad "actuator_gain"
[ "$(tr -d '\n ' <"$tmp/j" | grep -o '"effect":"param_[a-z_]*","params"' | sort -u | wc -l)" -eq 3 ] && ok || bad "exactly three effects"
# the held-out record within 0.5 dB and a few % NRMSE
tr -d '\n ' <"$tmp/j" | sed -n 's/.*"holdout":{"gap_before_db":\([-0-9.e+]*\),"gap_after_db":\([-0-9.e+]*\),.*"nrmse_after":{"zs":\([-0-9.e+]*\),"zu":\([-0-9.e+]*\)}.*/\1 \2 \3 \4/p' >"$tmp/h"
awk '{exit !(NF == 4 && $1 > 2 && $2 < 0.5 && $3 < 0.03 && $4 < 0.03)}' "$tmp/h" && ok || bad "held-out prediction: $(cat "$tmp/h")"
grep -q '"unsure": false' "$tmp/j" && ok || bad "not unsure"
# the held-out table and series
grep '^#' "$tmp/ht" | tail -1 | grep -qx '# f_hz output meas_amp meas_phase_deg bare_amp bare_phase_deg fitted_amp fitted_phase_deg coherence' && ok || bad "table header"
# median |dB| of fitted and bare against the record's estimate, every bin
med() { awk -v c="$1" '!/^#/ {d = 20 * log($c / $3) / log(10); print (d < 0 ? -d : d)}' "$tmp/ht" | sort -g |
        awk '{a[NR] = $1} END {print (NR > 200 ? a[int(NR / 2)] : 99)}'; }
awk -v f="$(med 7)" -v b="$(med 5)" 'BEGIN {exit !(f < 0.3 && b > 3)}' && ok || bad "table: fitted $(med 7) dB, bare $(med 5) dB from the estimate"
grep '^#' "$tmp/hs" | tail -1 | grep -qx '# t zs zu' && ok || bad "series header"
[ "$(grep -vc '^#' "$tmp/hs")" -eq 15000 ] && ok || bad "series: the record's samples"
# the series is the measured trace (offsets aside): NRMSE of zs below 3 %
grep -v '^#' $c/rec_c.ts | awk '{print $3}' >"$tmp/mz"
grep -v '^#' "$tmp/hs" | awk '{print $2}' | paste "$tmp/mz" - | awk '{m += $1 - $2; n++; a[n] = $1; b[n] = $2}
    END {m /= n; for (i = 1; i <= n; i++) {d = a[i] - b[i] - m; e += d * d; y += a[i] * a[i]} exit !(sqrt(e / y) < 0.03)}' && ok || bad "series tracks the measured zs"
# the text report names the findings and what the data do not determine
"$bin" diagnose $c/model.car $c/rec_a.ts $c/rec_b.ts >"$tmp/txt" && ok || bad "text run"
grep -q '^  param_ks: ks = 1[56]' "$tmp/txt" && ok || bad "text: ks"
grep -q "the data do not determine it" "$tmp/txt" && ok || bad "text: the undetermined key"

# refusals
expect_error "given both as a fit record and as --holdout" diagnose $c/model.car $c/rec_a.ts --holdout $c/rec_a.ts
grep -v '^#' $c/rec_a.ts | head -3000 | awk 'BEGIN {print "# t zr zs actuator"} {print $1, $2, $3, $5}' >"$tmp/cols.ts"
expect_error "cols.ts: columns 'zs actuator' differ from" diagnose $c/model.car $c/rec_b.ts "$tmp/cols.ts"
printf '# t zr actuator\n0 0 0\n' >"$tmp/noout.ts"
for i in $(seq 1 20); do printf '%s 0 0\n' "0.00$i"; done >>"$tmp/noout.ts"
expect_error "the header names no output, only the inputs" diagnose $c/model.car "$tmp/noout.ts"
expect_error "a MEASURED table; several experiments" diagnose $c/model.car tests/data/cases/none/measured.tsv $c/rec_a.ts
expect_error "--holdout-table and --holdout-series need --holdout" diagnose $c/model.car $c/rec_a.ts --holdout-table "$tmp/x"
expect_error "--mode 'chirp': auto, stepped, sweep, broadband or record" diagnose $c/model.car $c/rec_a.ts --mode chirp
expect_error "column 'zr': a half car has one road column per wheel pad: zr_f zr_r" diagnose examples/hatchback_half.car $c/rec_a.ts --mode record
expect_error "--candidates only apply" diagnose $c/model.car $c/rec_a.ts --candidates none
awk 'NR == 3000 {next} {print}' $c/rec_a.ts >"$tmp/gap.ts"
expect_error "non-uniform sampling" diagnose $c/model.car "$tmp/gap.ts" $c/rec_b.ts
awk 'NR == 500 {$1 = "0.5"} {print}' $c/rec_a.ts >"$tmp/dec.ts"
expect_error "time not strictly increasing" diagnose $c/model.car "$tmp/dec.ts" $c/rec_b.ts
awk 'NR == 700 {$3 = "nan"} {print}' $c/rec_a.ts >"$tmp/nan.ts"
expect_error "'nan' in the middle of the series" diagnose $c/model.car "$tmp/nan.ts" $c/rec_b.ts
awk 'NR == 3 {print "# t zs zu actuator"; next} {print $1, $3, $4, $5}' $c/rec_a.ts >"$tmp/nozr.ts"
expect_error "column 'zr': missing" diagnose $c/model.car "$tmp/nozr.ts" $c/rec_b.ts

# a nonlinear effect through the rig driven by the records (rig --series makes
# them here: this checks the plumbing; tests/test_nlrecords.c is the blind suite)
q=examples/rmit_quarter.car
for a in 0.006 0.01; do
    awk -v a=$a 'BEGIN {print "# t zr"; for (k = 0; k < 2400; k++) {t = k / 200;
         printf "%.6f %.9g\n", t, a * (t < 1 ? t : 1) * sin(6.2831853 * (0.5 * t + 0.6 * t * t))}}' >"$tmp/in$a.ts"
    "$bin" rig $q --series "$tmp/in$a.ts" --effect friction_susp:F=200 --outputs zs_acc,travel --noise 0.005 >"$tmp/fr$a.ts"
done
"$bin" diagnose $q "$tmp/fr0.006.ts" "$tmp/fr0.01.ts" --json >"$tmp/nl.json" && ok || bad "nonlinear records run"
grep -q '"effect": *"friction_susp"' "$tmp/nl.json" && ok || bad "friction_susp first: $(head -c 300 "$tmp/nl.json")"
tr -d ' \n' <"$tmp/nl.json" | sed -n 's/.*"effects":\[{"effect":"friction_susp","params":{"F":\([0-9.e+-]*\)}.*/\1/p' |
    awk '{exit !($1 > 190 && $1 < 210)}' && ok || bad "friction_susp F: $(tr -d ' \n' <"$tmp/nl.json" | head -c 400)"
"$bin" diagnose $q "$tmp/fr0.006.ts" "$tmp/fr0.01.ts" | grep -q '^nonlinear candidates' && ok || bad "candidates line"

# an actuator force proportional to the road: the two paths cannot be told
# apart, so the gaps compare the response to the road with the actuator's
# part left in on both sides (finite, not NaN), and the report is unsure
for a in 0.006 0.01; do
    awk 'NR == 1 {print "# t zr actuator"; next} {print $1, $2, 2000 * $2}' "$tmp/in$a.ts" >"$tmp/ca$a.ts"
    "$bin" rig $q --series "$tmp/ca$a.ts" -s ks=25000 --outputs zs_acc,travel --noise 0.005 \
        --seed 5 >"$tmp/col$a.ts"
done
"$bin" diagnose $q "$tmp/col0.006.ts" "$tmp/col0.01.ts" --json >"$tmp/col.json" && ok || bad "collinear records run"
tr -d ' \n' <"$tmp/col.json" >"$tmp/col1.json"
grep -q '"gap_before_db":[0-9]' "$tmp/col1.json" && grep -q '"gap_after_db":[0-9]' "$tmp/col1.json" &&
    ok || bad "collinear inputs: gaps not finite: $(head -c 200 "$tmp/col1.json")"
grep -q '"estimate_inputs":\["road"\]' "$tmp/col1.json" && ok || bad "collinear: estimate_inputs"
grep -q '"unsure":true,"why":"theroadandactuatorinputsarenearlycollinear' "$tmp/col1.json" &&
    ok || bad "collinear: not unsure"
"$bin" diagnose $q "$tmp/col0.006.ts" "$tmp/col0.01.ts" | grep -q "nearly collinear: gaps from the response relative to the road" &&
    ok || bad "collinear: text note"
tr -d ' \n' <"$tmp/j" | grep -q '"estimate_inputs":\["road","actuator"\]' && ok || bad "labrig: estimate_inputs"

# free-decay records: a drop of a quarter car whose damper is half the file's
# (the rig's records: the CLI's plumbing; blind tests in tests/test_records_decay.c)
awk 'BEGIN {print "# t zr"; for (k = 0; k < 2500; k++) printf "%.6f 0\n", k / 500}' >"$tmp/still.ts"
qd=examples/rmit_quarter.car
for a in 0.02 0.04 0.03; do
    "$bin" rig $qd --series "$tmp/still.ts" --release $a --outputs zs,zu -s cs=1000 --noise 0.002 --seed 3 >"$tmp/drop$a.ts"
done
"$bin" diagnose $qd "$tmp/drop0.02.ts" "$tmp/drop0.04.ts" --holdout "$tmp/drop0.03.ts" --json \
    --holdout-series "$tmp/dhs" >"$tmp/j" 2>"$tmp/e" && ok || bad "drop run: $(cat "$tmp/e")"
within "$(param param_cs cs)" 1000 && ok || bad "drop: cs $(param param_cs cs)"
grep -q '"friction_signature": false' "$tmp/j" && ok || bad "drop: no friction signature"
tr -d '\n ' <"$tmp/j" | grep -q '"decay":\[{"record":"[^"]*drop0.02.ts","output":"zs","measured":{"half_cycles":' && ok || bad "drop: decay shapes"
grep -q '"excited_band_hz": \[null, null\]' "$tmp/j" || tr -d '\n ' <"$tmp/j" | grep -q '"excited_band_hz":\[null,null\]' && ok || bad "drop: no excited band"
grep '^#' "$tmp/dhs" | tail -1 | grep -qx '# t zs zu' && ok || bad "drop series header"
"$bin" diagnose $qd "$tmp/drop0.02.ts" "$tmp/drop0.04.ts" >"$tmp/txt" && ok || bad "drop text run"
grep -q '^free decays (no excited band)' "$tmp/txt" && ok || bad "drop text: no band"
grep -q '^decay .*drop0.02.ts zs: [0-9]* half-cycles' "$tmp/txt" && ok || bad "drop text: decay line"
"$bin" rig $qd --series "$tmp/still.ts" --release 0.02 --outputs zs >"$tmp/drop_zs.ts"
expect_error "drop_zs.ts: a free-decay record (the road is still, no actuator) needs a column for every DOF of the model, its first row the released state: 'zu' is missing" diagnose $qd "$tmp/drop_zs.ts" --mode record
# suspension friction of 1500 N, beyond its search limit (30 % of the static tire load:
# 1059 N), on two 4 s chirps (the rig's records: the CLI's plumbing; blind test in
# tests/test_nlrecords.c): printed at the limit, not a finding, and unsure saying so
for a in 0.008 0.012; do
    awk -v a=$a 'BEGIN {print "# t zr"; for (k = 0; k < 2000; k++) {t = k / 500; printf "%.6f %.9g\n", t, a * (t < 0.5 ? 2 * t : 1) * sin(6.283185307179586 * (0.5 * t + 1.8 * t * t))}}' >"$tmp/c$a.ts"
    "$bin" rig $qd --series "$tmp/c$a.ts" --effect friction_susp:F=1500 --outputs zs_acc,travel --noise 0.005 --seed 4 >"$tmp/fb$a.ts"
done
"$bin" diagnose $qd "$tmp/fb0.008.ts" "$tmp/fb0.012.ts" >"$tmp/txt" && ok || bad "friction at the limit: run"
grep -q '^  friction_susp: F = 1059\.[0-9]* +/- [0-9.e+]* AT A SEARCH LIMIT' "$tmp/txt" && ok || bad "friction at the limit: the effect line"
grep -qx 'UNSURE: friction_susp: F ended at its search limit (1059\.[0-9]*): not a finding' "$tmp/txt" && ok || bad "friction at the limit: unsure"
# a held-out drop's table: amplitude per half-cycle, the first the release (30 mm)
"$bin" diagnose $qd "$tmp/drop0.02.ts" --holdout "$tmp/drop0.03.ts" --holdout-table "$tmp/dt" >/dev/null && ok || bad "drop table run"
grep '^#' "$tmp/dt" | tail -1 | grep -qx '# output half t_s meas_amp bare_amp fitted_amp meas_decrement bare_decrement fitted_decrement' && ok || bad "drop table header"
awk '$1 == "zs" && $2 == 0 {exit !($3 < 0.01 && $4 > 0.0295 && $4 < 0.0305)}' "$tmp/dt" && grep -q '^zs 0 ' "$tmp/dt" && ok || bad "drop table: the release"
# the half car's drops with friction (tests/data/cases/halfcar_drop): friction's
# signature seen, 15 N in each suspension fitted through the four-poster rig
c=tests/data/cases/halfcar_drop
"$bin" diagnose $c/model.car $c/drop_20mm.ts $c/drop_40mm.ts --holdout $c/drop_30mm.ts --json \
    --holdout-series "$tmp/dhs" --holdout-table "$tmp/dt" >"$tmp/j" 2>"$tmp/e" && ok || bad "halfcar_drop run: $(cat "$tmp/e")"
# its decay table: the fitted friction follows the measured half-cycles (3 % down to a
# quarter of the first, 6 % below, near sticking), and the decrement grows as the
# amplitude falls; the bare model's stays, so it rings on
awk '$1 != "z" {next} $2 == 0 {a0 = $4} $4 != "nan" && $6 != "nan" {n++; d = $6 / $4 - 1; if (d < 0) d = -d; if (d > ($4 > a0 / 4 ? 0.03 : 0.06)) off++}
     $7 != "nan" {if (!m++) {f = $7; fb = $8} l = $7; lb = $8; ab = $5; am = $4}
     END {exit !(n >= 8 && !off && l > 1.5 * f && lb < 1.1 * fb && lb > 0.9 * fb && ab > 1.5 * am)}' "$tmp/dt" && ok || bad "halfcar_drop: the decay table"
grep -q '^pitch ' "$tmp/dt" && bad "halfcar_drop table: pitch has no half-cycles" || ok
grep -q '"friction_signature": true' "$tmp/j" && ok || bad "halfcar_drop: friction signature"
fr() { tr -d '\n ' <"$tmp/j" | sed -n "s/.*\"effects\":\[.*{\"effect\":\"friction_susp_$1\",\"params\":{\"F\":\([-0-9.e+]*\)}.*/\1/p" | head -1; }
awk -v a="$(fr f)" -v b="$(fr r)" 'BEGIN {exit !(a > 13.5 && a < 16.5 && b > 13.5 && b < 16.5)}' && ok || bad "halfcar_drop: friction $(fr f) $(fr r)"
grep -q '"unsure": false' "$tmp/j" && ok || bad "halfcar_drop: not unsure"
tr -d '\n ' <"$tmp/j" | sed -n 's/.*"holdout":{"gap_before_db":\([-0-9.e+]*\),"gap_after_db":\([-0-9.e+]*\),.*"nrmse_after":{"z":\([-0-9.e+]*\),.*/\1 \2 \3/p' >"$tmp/h"
awk '{exit !(NF == 3 && $1 > 3 && $2 < 0.5 && $3 < 0.02)}' "$tmp/h" && ok || bad "halfcar_drop held out: $(cat "$tmp/h")"
tr -d '\n ' <"$tmp/j" | grep -q '"ms":{"value":300,"sigma":[^,]*,"model_value":300,"state":"notdeterminedbythedata"}' && ok || bad "halfcar_drop: the mass scale kept"
grep '^#' "$tmp/dhs" | tail -1 | grep -qx '# t z pitch zu_f zu_r travel_f travel_r z_acc pitch_acc' && ok || bad "halfcar_drop series header"
[ "$(grep -vc '^#' "$tmp/dhs")" -eq 3001 ] && ok || bad "halfcar_drop series: the record's samples"
# its sensor noise: pitch and pitch_acc of a drop at the CG do not move above their noise
# and are not counted; z's is the records' 20 um against z's own RMS
tr -d '\n ' <"$tmp/j" | sed -n 's/.*"noise":{"nrmse":[^,]*,"outputs":{"z":{"nrmse":\([-0-9.e+]*\),"estimate":"signal"},"pitch":{"nrmse":[^,]*,"estimate":"noise_only"}.*"pitch_acc":{"nrmse":[^,]*,"estimate":"noise_only"}}}.*/\1/p' >"$tmp/nz"
want=$(for f in 20 40; do grep -v '^#' $c/drop_${f}mm.ts | awk '{s += $4 * $4; n++} END {print 4e-10 / (s / n)}'; done | awk '{s += $1} END {print sqrt(s / 2)}')
awk -v g="$(cat "$tmp/nz")" -v w="$want" 'BEGIN {exit !(g != "" && g > 0.85 * w && g < 1.15 * w)}' && ok || bad "halfcar_drop: z noise $(cat "$tmp/nz"), want $want"
for f in 20 40; do awk '/^#/ {print; next} {$11 = 0; print}' $c/drop_${f}mm.ts >"$tmp/d$f.ts"; done
"$bin" diagnose $c/model.car "$tmp/d20.ts" "$tmp/d40.ts" >"$tmp/txt" && ok || bad "halfcar_drop, pitch_acc zero: run"
grep -qx 'sensor noise (estimated from the data): NRMSE [0-9.]* % over 6 of 8 outputs; noise alone, not counted (no motion above it): pitch; not estimated, taken as 0 (the third differences vanish): pitch_acc' "$tmp/txt" && ok || bad "halfcar_drop: the noise line: $(grep 'sensor noise' "$tmp/txt")"
# ... with the file's front spring 9 % stiff as well: friction and ksf fitted jointly
"$bin" diagnose $c/model.car $c/drop_20mm.ts $c/drop_40mm.ts --holdout $c/drop_30mm.ts --json \
    -s ksf=17500 >"$tmp/j" 2>"$tmp/e" && ok || bad "halfcar_drop ksf run: $(cat "$tmp/e")"
awk -v a="$(fr f)" -v b="$(fr r)" 'BEGIN {exit !(a > 14.25 && a < 15.75 && b > 14.25 && b < 15.75)}' && ok || bad "halfcar_drop ksf: friction $(fr f) $(fr r)"
k=$(tr -d '\n ' <"$tmp/j" | sed -n 's/.*"effects":\[.*{"effect":"param_ksf","params":{"ksf":\([-0-9.e+]*\)}.*/\1/p' | head -1)
awk -v k="$k" 'BEGIN {exit !(k > 15200 && k < 16800)}' && ok || bad "halfcar_drop ksf: ksf $k"
grep -q '"unsure": false' "$tmp/j" && ok || bad "halfcar_drop ksf: not unsure"


# a half car on a four-poster rig: chirp records of a road at speed from an
# independent RK4 (tests/gen_halfcar.awk), rear springs 20 % softer than the file
h=examples/hatchback_half.car
awk -v amp=0.006 -v delay=0.2 -v ksr=24000 -v noise=2e-5 -v seed=1 -f tests/gen_halfcar.awk >"$tmp/h1.ts"
awk -v amp=0.004 -v delay=0.12 -v ksr=24000 -v noise=2e-5 -v seed=2 -f tests/gen_halfcar.awk >"$tmp/h2.ts"
awk -v amp=0.005 -v delay=0.16 -v ksr=24000 -v noise=2e-5 -v seed=3 -f tests/gen_halfcar.awk >"$tmp/h3.ts"
"$bin" diagnose $h "$tmp/h1.ts" "$tmp/h2.ts" --holdout "$tmp/h3.ts" --json --holdout-table "$tmp/hht" \
    --holdout-series "$tmp/hhs" >"$tmp/hj" 2>"$tmp/e" && ok || bad "half car run: $(cat "$tmp/e")"
cp "$tmp/hj" "$tmp/j"
within "$(param param_ksr ksr)" 24000 && ok || bad "ksr $(param param_ksr ksr)"
[ "$(tr -d '\n ' <"$tmp/hj" | grep -o '"effect":"param_[a-z_]*","params"' | sort -u | wc -l)" -eq 1 ] && ok || bad "half car: one effect"
tr -d '\n ' <"$tmp/hj" | grep -q '"gap":{"output":"[a-z_]*","input":"f"' && ok || bad "half car: gap input"
tr -d '\n ' <"$tmp/hj" | grep -q '"gaps":\[{"output":"z","input":"f","band":' && ok || bad "half car: gaps"
tr -d '\n ' <"$tmp/hj" | grep -q '"estimate_inputs":\["f"\]' && ok || bad "half car: estimate inputs"
tr -d '\n ' <"$tmp/hj" | sed -n 's/.*"holdout":{"gap_before_db":\([-0-9.e+]*\),"gap_after_db":\([-0-9.e+]*\),.*/\1 \2/p' >"$tmp/h"
awk '{exit !(NF == 2 && $1 > 0.2 && $2 < 0.1)}' "$tmp/h" && ok || bad "half car held out: $(cat "$tmp/h")"
grep -q '"unsure": false' "$tmp/hj" && ok || bad "half car: not unsure"
grep '^#' "$tmp/hht" | tail -1 | grep -qx '# f_hz output input meas_amp meas_phase_deg bare_amp bare_phase_deg fitted_amp fitted_phase_deg coherence' && ok || bad "half car table header"
awk '!/^#/ && $3 != "f" {exit 1}' "$tmp/hht" && ok || bad "half car table: relative to pad f"
grep '^#' "$tmp/hhs" | tail -1 | grep -qx '# t z pitch zu_f zu_r' && ok || bad "half car series header"
[ "$(grep -vc '^#' "$tmp/hhs")" -eq 4000 ] && ok || bad "half car series: the record's samples"
"$bin" diagnose $h "$tmp/h1.ts" "$tmp/h2.ts" >"$tmp/txt" && ok || bad "half car text run"
grep -q '^  param_ksr: ksr = 2[34]' "$tmp/txt" && ok || bad "half car text: ksr"
grep -q '^  z f: between ' "$tmp/txt" && ok || bad "half car text: gaps per series"
grep -q 'relative to pad f' "$tmp/txt" && ok || bad "half car text: the reference pad"

summary
