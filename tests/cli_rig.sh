#!/bin/sh
# CLI tests for `ridefrf rig`: MEASURED format, row order, determinism with
# --seed, time series, damper tables, and every usage error (exit 2).
. tests/lib.sh
q=examples/rmit_quarter.car

"$bin" rig --help >/dev/null && ok || bad "help"
# format: last comment line names the columns; rows amplitude-major, then output, then frequency
"$bin" rig $q --grid log:0.8:12:5 --amps 0.003,0.006 --outputs zs_acc,travel >"$tmp/t" && ok || bad "run"
grep '^#' "$tmp/t" | tail -1 | grep -qx '# f_hz road_amp_m output amp phase_deg mean h2_amp h3_amp' && ok || bad "header"
grep -q '^# truth: none' "$tmp/t" && ok || bad "truth line"
[ "$(grep -vc '^#' "$tmp/t")" -eq 20 ] && ok || bad "row count"
grep -v '^#' "$tmp/t" | awk '{print $2, $3}' | uniq | tr '\n' ';' |
    grep -qx '0.003 zs_acc;0.003 travel;0.006 zs_acc;0.006 travel;' && ok || bad "row order"
grep -v '^#' "$tmp/t" | awk 'NF != 8 || $5 <= -180 || $5 > 180 {e = 1} END {exit e}' && ok || bad "columns/phase"
# 12 significant digits
grep -v '^#' "$tmp/t" | head -1 | awk '{exit length($4) < 12}' && ok || bad "digits"
# linear: the rig equals frf (zs_acc magnitude per metre times the amplitude) to 1e-5
"$bin" rig $q --freqs 2.385 --amps 0.004 --outputs zs_acc | grep -v '^#' | awk '{print $4 / 0.004}' >"$tmp/r"
"$bin" frf $q --outputs zs_acc --grid lin:2.385:3:2 | grep -v '^#' | head -1 | awk '{print $2}' >"$tmp/f"
paste "$tmp/r" "$tmp/f" | awk '{d = $1 / $2 - 1; if (d < 0) d = -d; exit d > 1e-5}' && ok || bad "rig != frf"
# determinism with --seed, and the seed matters
"$bin" rig $q --effect friction_body:F=30 --grid log:1:10:4 --amps 0.005 --noise 0.01,0.5 --seed 11 >"$tmp/a"
"$bin" rig $q --effect friction_body:F=30 --grid log:1:10:4 --amps 0.005 --noise 0.01,0.5 --seed 11 >"$tmp/b"
"$bin" rig $q --effect friction_body:F=30 --grid log:1:10:4 --amps 0.005 --noise 0.01,0.5 --seed 12 >"$tmp/c"
cmp -s "$tmp/a" "$tmp/b" && ok || bad "same seed differs"
cmp -s "$tmp/a" "$tmp/c" && bad "seed has no effect" || ok
grep -q '^# truth: friction_body:F=30' "$tmp/a" && ok || bad "truth echo"
grep -q '^# noise: .*seed 11' "$tmp/a" && ok || bad "noise echo"
# combined effects, tire_liftoff without a value, param_ and tire_damping
"$bin" rig $q --effect damper_asym:c_comp=900,c_reb=2600 --effect tire_liftoff --effect tire_damping:ct=300 \
    --effect param_ms:ms=350 --freqs 11 --amps 0.01 >"$tmp/e" && ok || bad "combined effects"
grep -q "tire_liftoff:static_load=3736.3" "$tmp/e" && ok || bad "default static load"
grep -q "ms=350 .*ct=300" "$tmp/e" && ok || bad "linear effects change the model"
# CSV
"$bin" rig $q --freqs 3 --amps 0.004 --outputs travel --format csv >"$tmp/csv"
head -1 "$tmp/csv" | grep -qx 'f_hz,road_amp_m,output,amp,phase_deg,mean,h2_amp,h3_amp' && ok || bad "csv header"
[ "$(wc -l <"$tmp/csv")" -eq 2 ] && ok || bad "csv rows"
# time series: one frequency, one amplitude; columns named; whole cycles
"$bin" rig $q --freqs 2 --amps 0.004 --timeseries "$tmp/ts" >/dev/null && ok || bad "timeseries run"
grep '^#' "$tmp/ts" | tail -1 | grep -qx '# t zr zs zu zs_acc zu_acc travel tire_force' && ok || bad "ts header"
grep -v '^#' "$tmp/ts" | awk 'NR == 1 && $2 != 0 {e = 1} NF != 8 {e = 1} END {exit e || NR < 100}' && ok || bad "ts rows"
# damper table: a linear F = cs v table equals the model
printf '# v F\n-1 -2000\n0 0\n1 2000\n' >"$tmp/lin.tsv"
"$bin" rig $q --freqs 4 --amps 0.004 --outputs travel | grep -v '^#' | awk '{print $4}' >"$tmp/x1"
"$bin" rig $q --freqs 4 --amps 0.004 --outputs travel --damper-table "$tmp/lin.tsv" | grep -v '^#' | awk '{print $4}' >"$tmp/x2"
paste "$tmp/x1" "$tmp/x2" | awk '{d = $1 / $2 - 1; if (d < 0) d = -d; exit d > 1e-6}' && ok || bad "linear table"

# usage errors
expect_error "unknown effect 'friction_bdy' (did you mean 'friction_body'?)" rig $q --effect friction_bdy:F=3
expect_error "unknown parameter 'c_com' (did you mean 'c_comp'?)" rig $q --effect damper_asym:c_com=3
expect_error "needs F=VALUE" rig $q --effect friction_susp
expect_error "F must be >= 0" rig $q --effect friction_susp:F=-2
expect_error "kb must be > 0" rig $q --effect damper_topmount:kb=0
expect_error "expected P=V" rig $q --effect friction_body:40
expect_error "not a number" rig $q --effect tire_stiffening:k3=abc
expect_error "--effect param_ms: ms is set twice (also by param_ms)" rig $q --effect param_ms:ms=350 --effect param_ms:ms=360
expect_error "--effect damper_asym: c_comp is set twice" rig $q --effect damper_asym:c_comp=900 --effect damper_asym:c_comp=800
# one coefficient per damper_asym: they combine
"$bin" rig $q --effect damper_asym:c_comp=900 --effect damper_asym:c_reb=2600 --freqs 3 --amps 0.004 >"$tmp/d1" &&
    "$bin" rig $q --effect damper_asym:c_comp=900,c_reb=2600 --freqs 3 --amps 0.004 >"$tmp/d2" &&
    grep -v '^# truth' "$tmp/d1" >"$tmp/d1b" && grep -v '^# truth' "$tmp/d2" >"$tmp/d2b" &&
    cmp -s "$tmp/d1b" "$tmp/d2b" && ok || bad "damper_asym halves combine"
expect_error "unknown output 'zs_ac' (did you mean 'zs_acc'?)" rig $q --outputs zs_ac
expect_error "--amps: 'x' is not a number > 0" rig $q --amps 0.003,x
expect_error "--amps: '0' is not a number > 0" rig $q --amps 0
expect_error "not both" rig $q --grid log:1:2:3 --freqs 1
# several points: consecutive segments (tests/cli_extract.sh checks them); the ts options need it
"$bin" rig $q --grid log:1:2:3 --amps 0.004 --timeseries "$tmp/z" >/dev/null && grep -c '^# segment' "$tmp/z" | grep -qx 3 && ok || bad "multi-point timeseries"
expect_error "need --timeseries" rig $q --ts-cycles 5
expect_error "--seed" rig $q --seed -3
expect_error "--noise" rig $q --noise 0.01,-1
expect_error "unknown option '--amp' (did you mean '--amps'?)" rig $q --amp 0.1
expect_error "--timeseries: quarter car only (this is a half car)" rig examples/rmit_half.car --timeseries "$tmp/x.ts"
expect_error "no MODEL" rig
printf '0 0\n0.1\n' >"$tmp/t1.tsv"
expect_error "$tmp/t1.tsv:2:" rig $q --damper-table "$tmp/t1.tsv"
printf '0 0\n-0.1 5\n' >"$tmp/t2.tsv"
expect_error "$tmp/t2.tsv:2: velocity" rig $q --damper-table "$tmp/t2.tsv"
expect_error "cannot open" rig $q --damper-table "$tmp/none.tsv"
printf '0 0\n0.1 0\n0.2 5\n' >"$tmp/t3.tsv"
expect_error "must rise strictly" rig $q --damper-table "$tmp/t3.tsv" --effect damper_topmount:kb=1e5
expect_error "must be > 0" rig $q --effect param_ms:ms=-3

# ---- driven by a record (--series) ----------------------------------------------
awk 'BEGIN {print "# t zr actuator"; for (k = 0; k < 1500; k++) {t = k / 500;
     printf "%.6f %.9g %.6g\n", t, 0.003 * sin(6.2831853 * (0.5 + 1.5 * t) * t), 20 * sin(6.2831853 * 3.1 * t)}}' >"$tmp/in.ts"
"$bin" rig $q --series "$tmp/in.ts" --effect friction_susp:F=40 >"$tmp/s1" && ok || bad "series run"
grep '^#' "$tmp/s1" | tail -1 | grep -qx '# t zr actuator zs zu zs_acc zu_acc travel tire_force' && ok || bad "series header"
grep -v '^#' "$tmp/s1" | awk 'NF != 9 {e = 1} END {exit e || NR != 1500}' && ok || bad "series rows"
grep -q '^# truth: friction_susp:F=40' "$tmp/s1" && ok || bad "series truth"
# t, zr and actuator echoed as read
grep -v '^#' "$tmp/s1" | awk '{print $1 + 0, $2 + 0, $3 + 0}' >"$tmp/s1in"
grep -v '^#' "$tmp/in.ts" | awk '{print $1 + 0, $2 + 0, $3 + 0}' | cmp -s - "$tmp/s1in" && ok || bad "series inputs echoed"
# the output is a record diagnose reads
"$bin" rig $q --series "$tmp/in.ts" -s ks=30000 --outputs zs_acc,travel >"$tmp/s2" &&
    "$bin" diagnose $q "$tmp/s2" --json | grep -q '"param_ks"' && ok || bad "series feeds diagnose"
# noise: seeded, and only where asked
"$bin" rig $q --series "$tmp/in.ts" --noise 0.01,0.001 --seed 5 >"$tmp/n1"
"$bin" rig $q --series "$tmp/in.ts" --noise 0.01,0.001 --seed 5 >"$tmp/n2"
"$bin" rig $q --series "$tmp/in.ts" --noise 0.01,0.001 --seed 6 >"$tmp/n3"
cmp -s "$tmp/n1" "$tmp/n2" && ok || bad "series same seed differs"
cmp -s "$tmp/n1" "$tmp/n3" && bad "series seed has no effect" || ok
# a drop: released from rest at the offset, decays to equilibrium (road still)
awk 'BEGIN {print "# t zr"; for (k = 0; k < 3000; k++) printf "%.6f 0\n", k / 500}' >"$tmp/still.ts"
"$bin" rig $q --series "$tmp/still.ts" --release 0.02 --outputs zs,zu >"$tmp/drop" && ok || bad "drop run"
grep -v '^#' "$tmp/drop" | head -1 | awk '{exit !($3 == 0.02 && $4 > 0.0020 && $4 < 0.00201)}' && ok || bad "drop start"
grep -v '^#' "$tmp/drop" | tail -1 | awk '{exit !($3 < 1e-5 && $3 > -1e-5)}' && ok || bad "drop decays"
grep -q '^# start: released from rest at zs = 0.02 m' "$tmp/drop" && ok || bad "drop start line"
# body friction: the body stops dead off its rest position
"$bin" rig $q --series "$tmp/still.ts" --release 0.02 --outputs zs --effect friction_body:F=150 |
    grep -v '^#' | tail -2 | awk '{z[NR] = $3} END {d = z[2] - z[1]; exit !(d == 0 && (z[2] > 1e-4 || z[2] < -1e-4))}' && ok || bad "drop friction stops dead"
expect_error "do not apply" rig $q --series "$tmp/in.ts" --amps 0.01
expect_error "do not apply" rig $q --series "$tmp/in.ts" --freqs 2
expect_error "--release needs --series" rig $q --release 0.01
expect_error "--release: 'x' is not a number" rig $q --series "$tmp/still.ts" --release x
expect_error "--noise '-1'" rig $q --series "$tmp/in.ts" --noise -1
expect_error "cannot open" rig $q --series "$tmp/missing.ts"
printf '# t zr\n0 0\n0.002 0\n0.003 0\n' >"$tmp/bad.ts"
expect_error "$tmp/bad.ts:" rig $q --series "$tmp/bad.ts"
printf '# t zx\n0 0\n' >"$tmp/bad2.ts"
expect_error "column 'zr': missing" rig $q --series "$tmp/bad2.ts"
expect_error "column 'zr': a half car has one road column per wheel pad: zr_f zr_r" rig examples/rmit_half.car --series "$tmp/in.ts"

summary
