#!/bin/sh
# CLI tests of diagnose on four-poster data (half and full cars): the practice
# case (rear springs 20 % soft, data from an independent implementation), the
# JSON and text reports, --table, --candidates, and the input column's errors
# (exit 2, file and line, nothing on stdout).
. tests/lib.sh
c=tests/data/cases/fourposter_ksr

"$bin" diagnose $c/model.car $c/measured.tsv --json >"$tmp/j" 2>"$tmp/e" && ok || bad "json run: $(cat "$tmp/e")"
for key in gap_before_db gap_after_db heldout_gap_before_db heldout_gap_after_db '"gap"' \
           '"input"' '"effects"' '"undetermined"' '"gaps"' '"heave_hz"' '"roll_hz"' '"ranking"'; do
    grep -q "$key" "$tmp/j" && ok || bad "json lacks $key"
done
if command -v python3 >/dev/null 2>&1; then
    python3 - "$tmp/j" <<'PY' && ok || bad "json content"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["effect"] == "param_ksr", d["effect"]
assert abs(d["params"]["ksr"] - 17600) < 0.05 * 17600, d["params"]
assert d["unsure"] is False and d["at_bound"] == []
assert [e["effect"] for e in d["effects"]] == ["param_ksr"]
assert d["heldout_gap_after_db"] < 0.2 * d["heldout_gap_before_db"]
assert d["gap"]["input"] in ("heave", "pitch", "roll", "warp")
assert d["undetermined"] == []          # roll and warp rows determine every key
assert len(d["ranking"]) >= 19 and d["ranking"][0]["effect"] == "param_ksr"
g = [x for x in d["gaps"] if x["output"] == "travel_rl" and x["input"] == "heave" and x["band"] == "below_body"]
assert len(g) == 1 and g[0]["gap_before_db"] > 1 and g[0]["gap_after_db"] < 0.3, g
PY
fi
"$bin" diagnose $c/model.car $c/measured.tsv --table "$tmp/t" >"$tmp/txt" && ok || bad "text run"
grep -q '^effect: param_ksr ksr = 17' "$tmp/txt" && ok || bad "text effect line"
grep -q '^modes: heave 1.36.* Hz, pitch 1.45.* Hz, roll 2.00.* Hz, wheel hop 11.6.*-12.7.* Hz' "$tmp/txt" && ok || bad "text modes line"
grep -q '^travel_rl heave: below_body' "$tmp/txt" && ok || bad "text per-series gaps"
# 13 (output, input) series at two amplitudes: 26 blocks of 7 columns
[ "$(grep -c '^# index' "$tmp/t")" -eq "$(awk '!/^#/ {print $2, $3, $4}' $c/measured.tsv | sort -u | wc -l)" ] && ok || bad "table blocks"
grep -v '^#' "$tmp/t" | awk 'NF && NF != 7 {e = 1} END {exit e}' && ok || bad "table columns"
grep -q '^# index 0: output .*, road_amp_m .*, input ' "$tmp/t" && ok || bad "table block header"
# heave and pitch rows alone: roll inertia and the bars cannot be seen
awk '/^#/ || $2 == "heave" || $2 == "pitch"' $c/measured.tsv >"$tmp/hp.tsv"
"$bin" diagnose $c/model.car "$tmp/hp.tsv" --json >"$tmp/hp" 2>"$tmp/e" && ok || bad "heave+pitch run"
if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["effect"]=="param_ksr" and abs(d["params"]["ksr"]-17600)<880; assert set(d["undetermined"])=={"param_ix","param_tf","param_tr","param_karbf","param_karbr"}, d["undetermined"]' "$tmp/hp" && ok || bad "heave+pitch: ksr, and roll keys undetermined"
fi
# --candidates with half/full names
"$bin" diagnose $c/model.car $c/measured.tsv --candidates none,param_ksf,param_karbr --json >"$tmp/c" && ok || bad "candidates run"
[ "$(grep -o '"score"' "$tmp/c" | wc -l)" -eq 3 ] && ok || bad "three candidates ranked"
expect_error "--candidates: 'param_ksrr' is not an effect of this full car (did you mean 'param_ksr'?)" \
    diagnose $c/model.car $c/measured.tsv --candidates none,param_ksrr
expect_error "--candidates: 'friction_body' is not an effect of this full car" \
    diagnose $c/model.car $c/measured.tsv --candidates friction_body
expect_error "--mode applies to time series" diagnose $c/model.car $c/measured.tsv --mode stepped

# the input column
h=examples/hatchback_half.car
printf '# f_hz input road_amp_m output amp phase_deg\n1 heave 0.003 z_acc 1 0\n1 roll 0.003 z_acc 1 0\n' >"$tmp/roll.tsv"
expect_error "roll.tsv:3: column 'input': 'roll' is not an input of a half car" diagnose $h "$tmp/roll.tsv"
printf '1 fl 0.003 z_acc 1 0\n' >"$tmp/fl.tsv"
expect_error "fl.tsv:1: column 'input': 'fl' is not an input of a half car (pads: f, r; patterns heave, pitch) (did you mean 'f'?)" diagnose $h "$tmp/fl.tsv"
printf '1 f 0.003 z_acc 1 0\n' >"$tmp/f.tsv"
expect_error "f.tsv:1: column 'input': 'f' is not an input of a full car" diagnose $c/model.car "$tmp/f.tsv"
printf '# f_hz road_amp_m output amp phase_deg\n1 0.003 z_acc 1 0\n' >"$tmp/noin.tsv"
expect_error "noin.tsv:1: column 'input': required for a full car" diagnose $c/model.car "$tmp/noin.tsv"
printf '# f_hz input road_amp_m output amp\n1 heave 0.003 zs 1\n' >"$tmp/q.tsv"
expect_error "q.tsv:1: column 'input': only for half and full cars" diagnose tests/data/cases/none/model.car "$tmp/q.tsv"
printf '1 heave 0.003 zs_acc 1 0\n' >"$tmp/out.tsv"
expect_error "out.tsv:1: column 'output': unknown output 'zs_acc' for this model" diagnose $c/model.car "$tmp/out.tsv"
printf '1 heave 0.003 z_acc 1 0\n1 heave 0.003 z_acc 2 0\n' >"$tmp/dup.tsv"
expect_error "dup.tsv:2: duplicated test point (f_hz 1, road_amp_m 0.003, same output and input as line 1)" diagnose $c/model.car "$tmp/dup.tsv"
printf '1 heave 0.003 z_acc 1 0\n2 heave 0.003 z_acc 1 0\n' >"$tmp/few.tsv"
expect_error "2 rows; the fit needs at least 4" diagnose $c/model.car "$tmp/few.tsv"

# the four-poster rig: its tables are what diagnose reads, and its truth comes back
"$bin" rig $c/model.car --effect param_ksr:ksr=17600 --noise 0.01,0.5 --grid log:0.5:20:20 >"$tmp/rig.tsv" 2>"$tmp/e" && ok || bad "rig run: $(cat "$tmp/e")"
grep -q '^# f_hz input road_amp_m output amp phase_deg mean h2_amp h3_amp$' "$tmp/rig.tsv" && ok || bad "rig header"
[ "$(awk '!/^#/ {print $2}' "$tmp/rig.tsv" | sort -u | tr '\n' ' ')" = "heave pitch roll warp " ] && ok || bad "rig patterns"
grep -q '^# dropped .* rows whose output the pattern does not move' "$tmp/rig.tsv" && ok || bad "rig drops unmoved outputs"
! awk '!/^#/ && $2 == "heave" && $4 == "roll_acc"' "$tmp/rig.tsv" | grep -q . && ok || bad "no roll under heave"
"$bin" diagnose $c/model.car "$tmp/rig.tsv" --json >"$tmp/rj" && ok || bad "diagnose the rig's table"
if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["effect"]=="param_ksr" and abs(d["params"]["ksr"]-17600)<880, d["params"]' "$tmp/rj" && ok || bad "rig -> diagnose: ksr"
fi
h=examples/hatchback_half.car
"$bin" rig $h --inputs f,pitch --outputs travel_f,tire_force_r --effect friction_susp_f:F=40 --grid log:1:5:3 --amps 0.004 >"$tmp/h.tsv" && ok || bad "half-car rig"
[ "$(grep -vc "^#" "$tmp/h.tsv")" -eq 12 ] && ok || bad "half-car rows: 2 inputs x 2 outputs x 3 frequencies"
"$bin" rig $h --inputs heave --outputs travel_f --grid log:1:5:3 --amps 0.004 --format csv >"$tmp/h.csv" && ok || bad "half-car csv"
head -1 "$tmp/h.csv" | grep -q '^f_hz,input,road_amp_m,output,amp,phase_deg,mean,h2_amp,h3_amp$' && ok || bad "csv header"
expect_error "--effect friction_susp_fl: 'fl' is not a corner of a half car (corners: f, r)" rig $h --effect friction_susp_fl:F=40
expect_error "--effect 'frictoin_susp_f': unknown effect for a half car" rig $h --effect frictoin_susp_f:F=40
expect_error "--effect friction_susp_f needs F=V" rig $h --effect friction_susp_f
expect_error "--effect damper_topmount_r: unknown parameter 'k' (it takes kb)" rig $h --effect damper_topmount_r:k=5
expect_error "--inputs: 'roll' is not a pad or pattern of this half car" rig $h --inputs heave,roll
expect_error "--outputs: 'roll_acc' is not an output of this half car" rig $h --outputs z_acc,roll_acc
expect_error "--timeseries: quarter car only (this is a half car)" rig $h --timeseries "$tmp/x.ts"
expect_error "--inputs: pads of half and full cars" rig tests/data/cases/none/model.car --inputs heave
expect_error "(after --effect)" rig $h --effect param_ms:ms=-3

# rig --series on a half car: a still record leaves everything at rest; both
# pads raised 2 mm and held carry the whole car up 2 mm, no pitch, no travel
# (statics); pad columns as read, every output by default; bad input
awk 'BEGIN {print "# t zr_f zr_r"; for (k = 0; k < 400; k++) print k * 0.005, 0, 0}' >"$tmp/still.ts"
"$bin" rig $h --series "$tmp/still.ts" >"$tmp/s" 2>"$tmp/e" && ok || bad "series still: $(cat "$tmp/e")"
grep -q '^# t zr_f zr_r z pitch zu_f zu_r ' "$tmp/s" && ok || bad "series columns"
awk '!/^#/ {for (i = 2; i <= NF; i++) if ($i != 0) e = 1} END {exit e}' "$tmp/s" && ok || bad "series still moves"
awk 'BEGIN {print "# t zr_f zr_r"; for (k = 0; k < 3000; k++) {z = k < 100 ? 0.002 * k / 100 : 0.002; print k * 0.005, z, z}}' >"$tmp/step.ts"
"$bin" rig $h --series "$tmp/step.ts" --outputs z,pitch,travel_f --format csv >"$tmp/s" 2>"$tmp/e" && ok || bad "series step"
[ "$(head -1 "$tmp/s")" = "t,zr_f,zr_r,z,pitch,travel_f" ] && ok || bad "series csv header: $(head -1 "$tmp/s")"
tail -1 "$tmp/s" | awk -F, '{exit !($2 == 0.002 && $4 > 0.0019999 && $4 < 0.0020001 && ($5 < 0 ? -$5 : $5) < 1e-7 && ($6 < 0 ? -$6 : $6) < 1e-7)}' \
    && ok || bad "series step: body not at the pads' 2 mm: $(tail -1 "$tmp/s")"
"$bin" rig $h --series "$tmp/step.ts" --effect friction_body_f:F=80 --outputs z >"$tmp/s" 2>"$tmp/e" && ok || bad "series friction"
grep -q '^# truth: friction_body_f:F=80' "$tmp/s" && ok || bad "series truth line"
expect_error "--series drives the pads by a record: --amps" rig $h --series "$tmp/still.ts" --amps 0.01
awk 'BEGIN {print "# t zr"; for (k = 0; k < 100; k++) print k * 0.01, 0}' >"$tmp/q.ts"
expect_error "column 'zr': a half car has one road column per wheel pad" rig $h --series "$tmp/q.ts"
# released from the body lifted 20 mm (no pitch), each wheel hanging at rest
# under it, ks/(ks + kt) of the lift (statics: ksf 27000, ksr 30000, kt 268000),
# on still pads: the energy decays and the car returns to equilibrium
awk 'BEGIN {print "# t zr_f zr_r"; for (k = 0; k < 1600; k++) print k * 0.005, 0, 0}' >"$tmp/still8.ts"
"$bin" rig $h --series "$tmp/still8.ts" --release 0.02 --outputs z,pitch,zu_f,zu_r,travel_f \
    >"$tmp/rel" 2>"$tmp/e" && ok || bad "release: $(cat "$tmp/e")"
grep -q '^# start: released from rest at z = 0.02 m, zu_f = 0.00183050847458 m, zu_r = 0.00201342281879 m' \
    "$tmp/rel" && ok || bad "release start line: $(grep '^# start' "$tmp/rel")"
awk '!/^#/ {print; exit}' "$tmp/rel" | awk '{d = 0.02 * 27000 / 295000;
    exit !($4 == 0.02 && $5 == 0 && ($6 - d < 0 ? d - $6 : $6 - d) < 1e-13 &&
           ($7 - 0.02 * 30000 / 298000 < 0 ? 0.02 * 30000 / 298000 - $7 : $7 - 0.02 * 30000 / 298000) < 1e-13 &&
           ($8 - (0.02 - d) < 0 ? 0.02 - d - $8 : $8 - (0.02 - d)) < 1e-13)}' && ok ||
    bad "release: first row not the released state: $(grep -v '^#' "$tmp/rel" | head -1)"
awk '!/^#/ {a = $4 < 0 ? -$4 : $4; if ($1 >= 1 && a > m1) m1 = a; if ($1 >= 4 && a > m4) m4 = a}
     END {exit !(m1 < 0.1 * 0.02 && m4 < 0.01 * m1)}' "$tmp/rel" && ok || bad "release: no free decay"
# the full car: every wheel at the given ZU, no roll
awk 'BEGIN {print "# t zr_fl zr_fr zr_rl zr_rr"; for (k = 0; k < 200; k++) print k * 0.005, 0, 0, 0, 0}' >"$tmp/still4.ts"
"$bin" rig examples/sedan_full.car --series "$tmp/still4.ts" --release 0.015,0.001 \
    --outputs z,pitch,roll,zu_fl,zu_rr --format csv >"$tmp/relf" && ok || bad "full-car release"
sed -n 2p "$tmp/relf" | awk -F, '{exit !($6 == 0.015 && $7 == 0 && $8 == 0 && $9 == 0.001 && $10 == 0.001)}' &&
    ok || bad "full-car release: first row $(sed -n 2p "$tmp/relf")"
expect_error "--release needs --series" rig $h --release 0.01
expect_error "--release: 'x' is not a number" rig $h --series "$tmp/still.ts" --release x
expect_error "--release '0.01,11': offsets must be within 10 m" rig $h --series "$tmp/still.ts" --release 0.01,11
expect_error "--release: at most 2 values" rig $h --series "$tmp/still.ts" --release 0.01,0.02,0.03

# progress of the rig's points on a terminal (script(1) gives stderr one): shown
# once a run lasts over a second, and never in a pipe
f=examples/sedan_full.car
"$bin" rig $f --effect friction_susp_rl:F=60 --grid log:0.5:20:6 >/dev/null 2>"$tmp/e" &&
    [ ! -s "$tmp/e" ] && ok || bad "rig writes to stderr in a pipe: $(cat "$tmp/e")"
if command -v script >/dev/null 2>&1; then
    # on_tty LABEL PATTERN COMMAND: COMMAND on a terminal shows PATTERN
    on_tty() {
        t0=$(date +%s)
        timeout 300 script -qefc "$3 >/dev/null" "$tmp/tty" >/dev/null 2>&1 </dev/null
        t1=$(date +%s)
        if tr '\r' '\n' <"$tmp/tty" | grep -q "$2"; then ok
        elif [ $((t1 - t0)) -le 2 ]; then skipped "$1 progress: the run took under 2 s, nothing to show"
        else bad "$1: no progress on a terminal after $((t1 - t0)) s"; fi
    }
    on_tty rig '^ridefrf rig: [0-9]*/320 points' "$bin rig $f --effect friction_susp_rl:F=60 --grid log:0.5:20:40"
    # one long record (issue 12): progress over its samples, quarter and full car; a
    # stiff tyre makes the steps per sample many (1.5-2 s of CPU each)
    awk 'BEGIN {print "# t zr"; for (k = 0; k < 60000; k++) {t = k / 100; printf "%.2f %.9g\n", t, 0.01 * sin(4.398 * t)}}' >"$tmp/long.ts"
    awk 'BEGIN {print "# t zr_fl zr_fr zr_rl zr_rr"; for (k = 0; k < 20000; k++) {t = k / 100; z = 0.01 * sin(4.398 * t)
         printf "%.2f %.9g %.9g 0 %.9g\n", t, z, 0.5 * z, z}}' >"$tmp/longf.ts"
    q=examples/rmit_quarter.car
    qs="$bin rig $q --series $tmp/long.ts --effect friction_susp:F=200 -s kt=3e8"
    fs="$bin rig $f --series $tmp/longf.ts --effect friction_susp_rl:F=60 -s ktf=2e8 -s ktr=2e8"
    on_tty "rig --series (quarter car)" '^ridefrf rig: [0-9]*/60000 samples' "$qs"
    on_tty "rig --series (full car)" '^ridefrf rig: [0-9]*/20000 samples' "$fs"
    # and in a pipe, nothing
    $qs >/dev/null 2>"$tmp/e" && [ ! -s "$tmp/e" ] && ok || bad "rig --series writes to stderr in a pipe: $(cat "$tmp/e")"
else
    bad "script (util-linux) missing: rig progress on a terminal not checked"
fi

summary
