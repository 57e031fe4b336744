#!/bin/sh
# CLI tests for `ridefrf extract` and time series in `ridefrf diagnose`: the
# round trip rig time series -> extract -> the rig's own MEASURED table, with
# and without noise; diagnose on a time series; every error (exit 2, empty
# stdout, a message naming the problem).
. tests/lib.sh
# compare MEASURED ($1, the rig's) with extracted ($2): every row found (same
# output, f within 1e-4, road amplitude within 1 %), then the largest
# relative amplitude error, phase error (deg), |mean| and |h2|, |h3| errors
# relative to amp must stay below $3 $4 $5 $6.
compare() {
    awk -v ta="$3" -v tp="$4" -v tm="$5" -v th="$6" '
    function abs(x) { return x < 0 ? -x : x }
    FNR == 1 { file++ }
    /^#/ || NF < 8 { next }
    file == 1 { n1++; F[n1] = $1; R[n1] = $2; O[n1] = $3; A[n1] = $4; P[n1] = $5; M[n1] = $6; H2[n1] = $7; H3[n1] = $8; next }
    { n2++; F2[n2] = $1; R2[n2] = $2; O2[n2] = $3; A2[n2] = $4; P2[n2] = $5; M2[n2] = $6; H22[n2] = $7; H32[n2] = $8 }
    END {
        for (i = 1; i <= n1; i++) {
            j = 0
            for (k = 1; k <= n2; k++)
                if (O2[k] == O[i] && abs(F2[k] / F[i] - 1) < 1e-4 && abs(R2[k] / R[i] - 1) < 1e-2) { j = k; break }
            if (!j) { print "missing row " F[i], R[i], O[i] > "/dev/stderr"; e = 1; continue }
            d = P2[j] - P[i]; if (d > 180) d -= 360; if (d < -180) d += 360
            if (abs(A2[j] / A[i] - 1) > ta || abs(d) > tp || abs(M2[j] - M[i]) > tm * A[i] ||
                abs(H22[j] - H2[i]) > th * A[i] || abs(H32[j] - H3[i]) > th * A[i]) {
                print "row " F[i], R[i], O[i] ": amp " A2[j] " vs " A[i] ", phase " P2[j] " vs " P[i] > "/dev/stderr"
                e = 1
            }
        }
        exit e || n1 < 4
    }' "$1" "$2"
}
q=examples/rmit_quarter.car
grid="--grid log:0.8:15:6 --amps 0.003,0.008"

"$bin" extract --help >/dev/null && ok || bad "help"
"$bin" diagnose --help | grep -q "time series" && ok || bad "diagnose help"
"$bin" --help | grep -q "^  extract" && ok || bad "verb listed"

# linear rig, no noise: fundamentals to 1e-3, phases to 0.05 deg
"$bin" rig $q $grid --timeseries "$tmp/ts" >"$tmp/meas" && ok || bad "rig run"
grep -c '^# segment' "$tmp/ts" | grep -qx 12 && ok || bad "12 segments described"
grep '^#' "$tmp/ts" | tail -1 | grep -qx '# t zr zs zu zs_acc zu_acc travel tire_force' && ok || bad "ts header"
# uniform sampling, t continuous
grep -v '^#' "$tmp/ts" | awk 'NR > 1 {d = $1 - p; if (NR == 2) d0 = d; if (d > d0 * 1.000001 || d < d0 * 0.999999) e = 1} {p = $1} END {exit e}' && ok || bad "uniform t"
"$bin" extract $q "$tmp/ts" >"$tmp/ext" 2>"$tmp/warn" && ok || bad "extract run"
[ ! -s "$tmp/warn" ] && ok || bad "warnings on clean rig data: $(cat "$tmp/warn")"
grep '^#' "$tmp/ext" | tail -1 | grep -qx '# f_hz road_amp_m output amp phase_deg mean h2_amp h3_amp' && ok || bad "extract header"
[ "$(grep -vc '^#' "$tmp/ext")" -eq 72 ] && ok || bad "72 rows (12 segments x 6 outputs)"
compare "$tmp/meas" "$tmp/ext" 1e-3 0.05 1e-3 1e-3 && ok || bad "round trip, linear"
# the extracted table is a valid MEASURED file (diagnose reads it back)
"$bin" diagnose $q "$tmp/ext" --json >"$tmp/d1" && ok || bad "diagnose on the extracted table"
grep -q '"effect": "none"' "$tmp/d1" && ok || bad "linear rig: effect none"
# an asymmetric damper (drift and even harmonics), no noise
"$bin" rig $q $grid --effect damper_asym:c_comp=900,c_reb=2600 --timeseries "$tmp/ts2" >"$tmp/meas2"
"$bin" extract $q "$tmp/ts2" >"$tmp/ext2" && ok || bad "extract damper_asym"
compare "$tmp/meas2" "$tmp/ext2" 1e-3 0.05 1e-3 1e-3 && ok || bad "round trip, damper_asym"
# with 1 % noise on every sample: within the statistics of ~500-7500 samples
"$bin" rig $q $grid --effect damper_asym:c_comp=900,c_reb=2600 --timeseries "$tmp/ts3" \
    --ts-noise 0.01 --seed 3 >"$tmp/meas3"
grep -q '^# noise: 0.01 times' "$tmp/ts3" && ok || bad "noise echoed"
cmp -s "$tmp/meas2" "$tmp/meas3" && ok || bad "--ts-noise changed the MEASURED table"
"$bin" extract $q "$tmp/ts3" >"$tmp/ext3" && ok || bad "extract noisy"
compare "$tmp/meas3" "$tmp/ext3" 5e-3 0.3 3e-3 4e-3 && ok || bad "round trip, 1 % noise"
# same seed, same file; CSV output
"$bin" rig $q $grid --effect damper_asym:c_comp=900,c_reb=2600 --timeseries "$tmp/ts3b" \
    --ts-noise 0.01 --seed 3 >/dev/null
cmp -s "$tmp/ts3" "$tmp/ts3b" && ok || bad "ts noise not reproducible"
"$bin" extract $q "$tmp/ts" --format csv >"$tmp/csv"
head -1 "$tmp/csv" | grep -qx 'f_hz,road_amp_m,output,amp,phase_deg,mean,h2_amp,h3_amp' && ok || bad "csv"
# diagnose reads a time series directly and finds the effect
"$bin" rig $q --grid log:0.8:15:8 --amps 0.003,0.006,0.009 --effect friction_body:F=40 \
    --timeseries "$tmp/ts4" --ts-noise 0.005 >/dev/null
"$bin" diagnose $q "$tmp/ts4" --json >"$tmp/d4" && ok || bad "diagnose on a time series"
grep -q '"effect": "friction_body"' "$tmp/d4" && ok || bad "friction_body found from the time series"
awk '/"F":/ {gsub(/,/, "", $2); if ($2 > 36 && $2 < 44) f = 1} END {exit !f}' "$tmp/d4" && ok || bad "F near 40"
# one point: the rig's own grid, t from the block start; settle 0 keeps all cycles
"$bin" rig $q --freqs 2.385 --amps 0.004 --ts-cycles 4 --timeseries "$tmp/ts5" >"$tmp/meas5"
"$bin" extract $q "$tmp/ts5" --settle 0,0 >"$tmp/ext5" && ok || bad "one point, settle 0"
compare "$tmp/meas5" "$tmp/ext5" 1e-6 1e-3 1e-6 1e-6 && ok || bad "one point on the rig grid: 1e-6"
# an actuator column in stepped sines: not separated, and said so
awk '/^# t zr/ {print $0 " actuator"; next} /^#/ {print; next} {print $0, 0.1 * $2}' "$tmp/ts5" >"$tmp/ts5a"
"$bin" extract $q "$tmp/ts5a" --settle 0,0 2>"$tmp/w5a" >/dev/null && ok || bad "stepped with an actuator column"
grep -q "the actuator column is not separated from the road in stepped sines" "$tmp/w5a" && ok || bad "actuator in steps: warned"

# a lab rig's chirps (an independent simulator's data: ks 1600, kt 3400, the
# actuator force recorded with the wrong sign, a distorted road plate):
# detected as a sweep, no rate limit, the road path separated from the
# actuator's; every row within 0.6 dB (RMS 0.2 dB) of the true response
c=tests/data/cases/labrig_chirp
"$bin" extract $c/model.car $c/rec_a.ts >"$tmp/lab" 2>/dev/null && ok || bad "labrig chirp extracted"
grep -q '^# mode: sweep (' "$tmp/lab" && ok || bad "labrig read as a sweep"
"$bin" extract $c/model.car $c/rec_a.ts --mode sweep >"$tmp/lab2" 2>/dev/null && ok || bad "--mode sweep: no rate limit"
grep -v '^#' "$tmp/lab" | awk '{print $1}' | sort -u -g >"$tmp/labf"
: >"$tmp/labx"
while read -r f; do
    "$bin" frf $c/model.car -s ks=1600 -s kt=3400 --outputs zs,zu --grid "lin:$f:$(awk -v f="$f" 'BEGIN {printf "%.15g", f * 1.000001}'):2" |
        grep -v '^#' | head -1 >>"$tmp/labx"
done <"$tmp/labf"
awk 'function abs(x) { return x < 0 ? -x : x }
    FNR == 1 { file++ }
    file == 1 { Z[$1] = $2; U[$1] = $4; next }
    /^#/ { next }
    { h = ($3 == "zs" ? Z[$1] : U[$1]); if (h == "") { e = 1; next }
      d = 20 * log($4 / $2 / h) / log(10); s += d * d; n++; if (abs(d) > m) m = abs(d) }
    END { if (e || n < 40 || m > 0.6 || sqrt(s / n) > 0.2) { print n, m, sqrt(s / n) > "/dev/stderr"; exit 1 } }' \
    "$tmp/labx" "$tmp/lab" && ok || bad "labrig sweep rows vs the true response"
# the frequency-response tables: two inputs, coherence, condition number
"$bin" extract $c/model.car $c/rec_a.ts --estimator h1 >"$tmp/h1" && ok || bad "h1 table"
grep -q '^# f_hz input output amp phase_deg coherence partial_coherence rel_err cond$' "$tmp/h1" && ok || bad "h1 header"
[ "$(grep -c '^# index' "$tmp/h1")" -eq 4 ] && ok || bad "4 blocks (zs, zu) x (road, actuator)"
grep -q '^# estimator: h1 (Welch, Hann, 50% overlap, segments of 1024 samples' "$tmp/h1" && ok || bad "h1 segments said"
"$bin" extract $c/model.car $c/rec_a.ts --estimator lpm --band 3:4 >"$tmp/lpm" && ok || bad "lpm table"
grep -v '^#' "$tmp/lpm" | awk 'NF && ($1 < 3 || $1 > 4 || $6 < 0.9 || $9 < 1) {e = 1} NF {n++} END {exit e || n < 100}' && ok || bad "lpm band 3-4 Hz, coherence > 0.9, cond >= 1"
"$bin" extract $c/model.car $c/rec_a.ts --estimator h1 --segment 2048 --format csv >"$tmp/h1c" && ok || bad "h1 csv"
head -1 "$tmp/h1c" | grep -qx 'f_hz,input,output,amp,phase_deg,coherence,partial_coherence,rel_err,cond' && ok || bad "csv header"
expect_error "--estimator h2 needs one input" extract $c/model.car $c/rec_a.ts --estimator h2
expect_error "--band '4:3': F1:F2 with 0 < F1 < F2 (Hz)" extract $c/model.car $c/rec_a.ts --estimator lpm --band 4:3
expect_error "--band 'x': expected F1:F2" extract $c/model.car $c/rec_a.ts --estimator lpm --band x
expect_error "--segment '1000': a power of two from 16 to 65536" extract $c/model.car $c/rec_a.ts --estimator h1 --segment 1000
expect_error "too few for h1" extract $c/model.car $c/rec_a.ts --estimator h1 --segment 65536
expect_error "no frequency bin in the band" extract $c/model.car $c/rec_a.ts --estimator h1 --band 300:400
# diagnose passes the extraction options through
expect_error "too short" diagnose $q "$tmp/ts" --min-cycles 20
expect_error "--window '2.5': a whole number" diagnose $q "$tmp/ts" --window 2.5
"$bin" diagnose $q "$tmp/ts4" --settle 0.6,3 --json >"$tmp/d4b" && ok || bad "diagnose --settle"
grep -q '"extract_mode": "stepped"' "$tmp/d4b" && ok || bad "diagnose JSON says how the series was read"
"$bin" diagnose $q "$tmp/ts4" | grep -q '^# time series read as: stepped (' && ok || bad "diagnose report says the mode"

# errors: exit 2, nothing on stdout
expect_error "cannot open" extract $q "$tmp/none"
expect_error "no TIMESERIES file given" extract $q
expect_error "cannot open" diagnose $q "$tmp/none"
expect_error "too short: " extract $q "$tmp/ts5"
expect_error "at least 3 are needed" extract $q "$tmp/ts5"
expect_error "too short" extract $q "$tmp/ts" --min-cycles 20
"$bin" rig $q --freqs 1.3,2.2 --amps 0.004 --timeseries "$tmp/noisy" --ts-noise 0.6 >/dev/null
expect_error "too noisy: the road zr" extract $q "$tmp/noisy" --mode stepped
expect_error "too noisy: the road zr" diagnose $q "$tmp/noisy" --mode stepped
# so noisy that no sine is seen: broadband, the frequency response instead
"$bin" extract $q "$tmp/noisy" | grep -q '^# mode: broadband (the road is no sine' && ok || bad "60 % noise: broadband"
# diagnose sends a broadband record to model updating (where --table does not apply)
expect_error "--table only apply to MEASURED tables" diagnose $q "$tmp/noisy" --table "$tmp/tb"
expect_error "--table only apply to MEASURED tables" diagnose $q "$tmp/ts" --mode broadband --table "$tmp/tb"
expect_error "--estimator 'h3': lrm, lpm, h1 or h2" extract $q "$tmp/ts" --estimator h3
expect_error "--mode 'stepwise': auto, stepped, sweep or broadband" extract $q "$tmp/ts" --mode stepwise
expect_error "--settle 'x'" extract $q "$tmp/ts" --settle x
expect_error "--settle '1.5': must be a number from 0 to 0.95" extract $q "$tmp/ts" --settle 1.5
expect_error "--window '2.5': a whole number" extract $q "$tmp/ts" --window 2.5
expect_error "unknown option '--setle' (did you mean '--settle'?)" extract $q "$tmp/ts" --setle 0
expect_error "need --timeseries" rig $q --ts-noise 0.01
expect_error "--ts-cycles '0'" rig $q --freqs 2 --amps 0.004 --timeseries "$tmp/z" --ts-cycles 0
expect_error "fewer than 4 samples per cycle" rig $q --freqs 2,30 --amps 0.004 --timeseries "$tmp/z" --ts-rate 50
expect_error "at most 10000000" rig $q --freqs 0.01,2 --amps 0.004 --timeseries "$tmp/z" --ts-rate 1e6
# malformed files
printf '# t zr zs_ac\n0 0 0\n' >"$tmp/b1"
expect_error "b1:1: column 'zs_ac': unknown output for this model (did you mean 'zs_acc'?)" extract $q "$tmp/b1"
printf '# t zr travel\n0 0 0\n0.01 0\n' >"$tmp/b2"
expect_error "b2:3: 2 columns, expected 3" extract $q "$tmp/b2"
grep -v '^#' "$tmp/ts5" | head -40 | awk 'BEGIN {print "# t zr travel"} {v = NR == 20 ? "nan" : $7; print $1, $2, v}' >"$tmp/b3"
expect_error "b3:21: column 'travel': 'nan' in the middle of the series" extract $q "$tmp/b3"
expect_error "b3:21: column 'travel': 'nan' in the middle of the series" diagnose $q "$tmp/b3"
grep -v '^#' "$tmp/ts5" | head -40 | awk 'BEGIN {print "# t zr travel"} NR != 30 {print $1, $2, $7}' >"$tmp/b4"
expect_error "b4:31: column 't': non-uniform sampling" extract $q "$tmp/b4"
grep -v '^#' "$tmp/ts5" | head -40 | awk 'BEGIN {print "# t zr travel"} {t = NR == 12 ? 0 : $1; print t, $2, $7}' >"$tmp/b5"
expect_error "b5:13: column 't': time not strictly increasing" extract $q "$tmp/b5"
awk 'BEGIN {printf "# t zr travel\n0 0 "; for (i = 0; i < 5000; i++) printf " "; print "0"}' >"$tmp/b6"
expect_error "b6:2: line longer than 4096 bytes" extract $q "$tmp/b6"
printf '# t zr travel\n0 0 0\n0.1 0\000 0\n' >"$tmp/b7"
expect_error "b7:3: NUL byte" extract $q "$tmp/b7"
printf '# t zr travel\n0 0 0\n0.1 0 0\n' >"$tmp/b8"
expect_error "b8: 2 samples; at least 16" extract $q "$tmp/b8"
printf '# zr t travel\n0 0 0\n' >"$tmp/b9"
expect_error "b9:1: column 't': missing" extract $q "$tmp/b9"
"$bin" rig $q --freqs 2 --amps 0.004 --timeseries "$tmp/tscsv" --format csv >/dev/null
expect_error "no column header" extract $q "$tmp/tscsv"
expect_error "quarter car" rig examples/rmit_half.car --timeseries "$tmp/z"

summary
