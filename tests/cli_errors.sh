#!/bin/sh
# Malformed input, every verb (issue 6): each case must exit with status 2,
# name the problem (file, line and field where there is one) on stderr, and
# print nothing on stdout, within a timeout (a hang is a failure).
#   RIDEFRF_WRAP    prepended to the binary, e.g. "valgrind --error-exitcode=3 -q"
#   RIDEFRF_TIMEOUT seconds per case (default 10)
#   RIDEFRF_VERBS   verbs of the model-file loop (default: all)
#   RIDEFRF_QUICK=1 grid and input/output cases for frf only (valgrind pass)
. tests/lib.sh
limit=${RIDEFRF_TIMEOUT:-10}


q=examples/rmit_quarter.car; h=examples/hatchback_half.car; f=examples/sedan_full.car
t=$tmp

# ---- files -----------------------------------------------------------------
quarter() { printf 'model = quarter\nms = 329\nmu = 31\nks = 23622\ncs = 2000\nkt = 212108\n'; }
quarter >"$t/ok.car"
: >"$t/empty.car"
# 4 KiB of deterministic binary garbage (a fixed LCG; NUL bytes included)
awk 'BEGIN { x = 2385; for (i = 0; i < 4096; i++) { x = (x * 1103515245 + 12345) % 2147483648; printf "%c", int(x / 8388608) } }' >"$t/garbage.car"
{ printf 'model = quarter\n# '; awk 'BEGIN { for (i = 0; i < 5000; i++) printf "x" }'; printf '\n'; } >"$t/long.car"
quarter | sed 1d >"$t/nomodel.car"
quarter | sed 's/quarter/quater/' >"$t/unkmodel.car"
{ quarter; echo 'kss = 5'; } >"$t/unkkey.car"
{ quarter; echo 'ks = 5'; } >"$t/dupkey.car"
quarter | sed '/^kt/d' >"$t/missing.car"
quarter | sed 's/^ks = .*/ks = stiff/' >"$t/notnum.car"
quarter | sed 's/^ks = .*/ks = 23622 N\/m/' >"$t/junk.car"
quarter | sed 's/^ks = .*/ks = nan/' >"$t/nan.car"
quarter | sed 's/^kt = .*/kt = -inf/' >"$t/inf.car"
quarter | sed 's/^ms = .*/ms = 0/' >"$t/zeromass.car"
quarter | sed 's/^mu = .*/mu = -31/' >"$t/negmass.car"
quarter | sed 's/^ks = .*/ks = 0/' >"$t/zerok.car"
quarter | sed 's/^cs = .*/cs = -2000/' >"$t/negdamp.car"
quarter | sed 's/^kt = .*/kt = 1e300/' >"$t/huge.car"
quarter | sed 's/^ks = .*/ks = 0x5c46/' >"$t/hex.car"
printf 'model = quarter\r\nms = 329\rmu = 31\n' >"$t/cr.car"
sed 's/^a *=.*/a = 0/' $f >"$t/a0.car"
sed 's/^b *=.*/b = -1.2/' $h >"$t/bneg.car"
sed 's/^tf *=.*/tf = 0/' $f >"$t/tf0.car"
sed 's/^iy *=.*/iy = 0/' $h >"$t/iy0.car"
sed 's/^ix *=.*/ix = -462/' $f >"$t/ix.car"
la=$(grep -n '^a *=' $f | cut -d: -f1); lb=$(grep -n '^b *=' $h | cut -d: -f1)
ltf=$(grep -n '^tf *=' $f | cut -d: -f1); liy=$(grep -n '^iy *=' $h | cut -d: -f1)
lix=$(grep -n '^ix *=' $f | cut -d: -f1)
mkdir "$t/dir.car"
# seats (doc/interface.md): all of seat_m, seat_k, seat_c or none
{ quarter; echo 'seat_m = 80'; echo 'seat_k = 60000'; } >"$t/seatpart.car"
{ quarter; echo 'seat_c = 900'; } >"$t/seatc.car"
{ quarter; echo 'seat_m = 80'; echo 'seat_k = 0'; echo 'seat_c = 900'; } >"$t/seatk0.car"
{ quarter; echo 'seat_m = 80'; echo 'seat_k = 60000'; echo 'seat_c = 900'; echo 'seat_x = 0.3'; } >"$t/seatx.car"
{ cat $h; echo 'seat_y = 0.3'; } >"$t/seaty.car"; lsy=$(wc -l <"$t/seaty.car")

# a MEASURED table (f_hz road_amp_m output amp phase_deg), 2 amplitudes x 12 f
awk 'BEGIN { print "# f_hz road_amp_m output amp phase_deg"
             for (a = 1; a <= 2; a++) for (i = 0; i < 12; i++) {
                 fr = 0.5 * exp(i * log(40) / 11); printf "%.6g %.6g zs_acc %.6g %.6g\n", fr, 0.002 * a, 0.01 * a * (1 + i), -10 * i } }' >"$t/meas.txt"
hdr='# f_hz road_amp_m output amp phase_deg'
rows() { grep -v '^#' "$t/meas.txt"; }

verbs_model() {  # verb and the arguments it needs besides MODEL
    case $1 in
    frf|modes|transmissibility) echo "";;
    comfort) echo "--road iso8608:C --speed 20";;
    sweep) echo "--param ms=300,400";;
    compare) echo "-s cs=1000 -s cs=3000";;
    diagnose) echo "$t/meas.txt";;
    rig) echo "--freqs 2 --amps 0.002";;
    extract) echo "$t/meas.txt";;
    esac
}
verbs="frf modes transmissibility comfort sweep compare diagnose rig"
"$bin" extract --help >/dev/null 2>&1 && verbs="$verbs extract"
verbs=${RIDEFRF_VERBS:-$verbs}   # CI's valgrind pass restricts the model-file loop

# ---- model files, every verb ---------------------------------------------------
for v in $verbs; do
    extra=$(verbs_model $v)
    # shellcheck disable=SC2086
    {
    expect_error "$t/none.car: cannot open" $v "$t/none.car" $extra
    expect_error "$t/empty.car: no 'model = quarter|half|full' line" $v "$t/empty.car" $extra
    expect_error "$t/garbage.car:1:" $v "$t/garbage.car" $extra
    expect_error "$t/long.car:2: line longer than 4096 bytes" $v "$t/long.car" $extra
    expect_error "$t/nomodel.car: no 'model = " $v "$t/nomodel.car" $extra
    expect_error "$t/unkmodel.car:1: key 'model': unknown model 'quater' (did you mean 'quarter'?)" $v "$t/unkmodel.car" $extra
    expect_error "$t/unkkey.car:7: key 'kss': unknown key for a quarter model (did you mean 'ks'?)" $v "$t/unkkey.car" $extra
    expect_error "$t/dupkey.car:7: key 'ks': duplicate (first given on line 4)" $v "$t/dupkey.car" $extra
    expect_error "$t/missing.car: key 'kt': required for a quarter model but missing" $v "$t/missing.car" $extra
    expect_error "$t/notnum.car:4: key 'ks': value 'stiff' is not a number" $v "$t/notnum.car" $extra
    expect_error "$t/junk.car:4: key 'ks': trailing text" $v "$t/junk.car" $extra
    expect_error "$t/nan.car:4: key 'ks': value 'nan' is not finite" $v "$t/nan.car" $extra
    expect_error "$t/inf.car:6: key 'kt': value '-inf' is not finite" $v "$t/inf.car" $extra
    expect_error "$t/zeromass.car:2: key 'ms': must be > 0 (got 0)" $v "$t/zeromass.car" $extra
    expect_error "$t/negmass.car:3: key 'mu': must be > 0 (got -31)" $v "$t/negmass.car" $extra
    expect_error "$t/zerok.car:4: key 'ks': must be > 0 (got 0)" $v "$t/zerok.car" $extra
    expect_error "$t/negdamp.car:5: key 'cs': must be >= 0 (got -2000)" $v "$t/negdamp.car" $extra
    expect_error "$t/huge.car:6: key 'kt': magnitude must be <=" $v "$t/huge.car" $extra
    expect_error "$t/hex.car:4: key 'ks':" $v "$t/hex.car" $extra
    expect_error "$t/cr.car:2: carriage return" $v "$t/cr.car" $extra
    expect_error "$t/a0.car:$la: key 'a': must be > 0 (got 0)" $v "$t/a0.car" $extra
    expect_error "$t/bneg.car:$lb: key 'b': must be > 0 (got -1.2)" $v "$t/bneg.car" $extra
    expect_error "$t/tf0.car:$ltf: key 'tf': must be > 0 (got 0)" $v "$t/tf0.car" $extra
    expect_error "$t/iy0.car:$liy: key 'iy': must be > 0 (got 0)" $v "$t/iy0.car" $extra
    expect_error "$t/ix.car:$lix: key 'ix': must be > 0" $v "$t/ix.car" $extra
    expect_error "$t/dir.car: cannot read" $v "$t/dir.car" $extra
    expect_error "$t/seatpart.car: key 'seat_c': required with seat_m" $v "$t/seatpart.car" $extra
    expect_error "$t/seatc.car: key 'seat_m': required with seat_c" $v "$t/seatc.car" $extra
    expect_error "$t/seatk0.car:8: key 'seat_k': must be > 0 (got 0)" $v "$t/seatk0.car" $extra
    expect_error "$t/seatx.car:10: key 'seat_x': unknown key for a quarter model" $v "$t/seatx.car" $extra
    expect_error "$t/seaty.car:$lsy: key 'seat_y': unknown key for a half model" $v "$t/seaty.car" $extra
    # command line common to every verb
    expect_error "unknown option '--hlep'" $v $q $extra --hlep
    expect_error "-s kss: unknown key for a quarter model (did you mean 'ks'?)" $v $q $extra -s kss=1
    expect_error "option -s needs a value" $v $q $extra -s
    expect_error "-s 'ks': expected key=value" $v $q $extra -s ks
    expect_error "-s ks: magnitude must be <= 1e+15 (got '1e400')" $v $q $extra -s ks=1e400
    expect_error "key 'ms': must be > 0 (got -5) (after -s overrides)" $v $q $extra -s ms=-5
    expect_error "-s model: the model kind cannot be overridden" $v $q $extra -s model=half
    }
done
expect_error "unknown verb 'frq' (did you mean 'frf'?)" frq $q
expect_error "unknown verb 'diagnos' (did you mean 'diagnose'?)" diagnos $q
expect_error "unknown verb ''" ""
timeout "$limit" $wrap "$bin" >"$t/out" 2>"$t/err"; rc=$?
[ $rc -eq 2 ] && [ ! -s "$t/out" ] && grep -q "usage: ridefrf VERB" "$t/err" && ok || bad "no verb: exit $rc"
for v in frf modes transmissibility sweep compare diagnose rig; do
    expect_error "no MODEL file given" $v
done

# ---- grids, every verb that has one -----------------------------------------
gverbs="frf transmissibility sweep compare rig"; iverbs="frf sweep compare"
[ "${RIDEFRF_QUICK:-0}" = 1 ] && { gverbs=frf; iverbs=frf; }
for v in $gverbs; do
    case $v in sweep) ex="--param ms=300,400";; compare) ex="-s cs=1000 -s cs=3000";; *) ex="";; esac
    # shellcheck disable=SC2086
    {
    expect_error "option --grid needs a value" $v $q $ex --grid
    expect_error "N must be a whole number from 2 to 100000000" $v $q $ex --grid log:1:10:0
    expect_error "N must be a whole number from 2 to 100000000" $v $q $ex --grid log:1:10:1
    expect_error "N must be a whole number from 2 to 100000000" $v $q $ex --grid lin:1:10:2.5
    expect_error "N must be a whole number from 2 to 100000000" $v $q $ex --grid log:1:10:100000001
    expect_error "N must be a whole number from 2 to 100000000" $v $q $ex --grid log:1:10:1e300
    expect_error "FMIN must be below FMAX" $v $q $ex --grid lin:10:1:5
    expect_error "FMIN must be below FMAX" $v $q $ex --grid log:5:5:5
    expect_error "FMIN must be > 0 on a log grid" $v $q $ex --grid log:0:10:5
    expect_error "FMIN must be > 0 on a log grid" $v $q $ex --grid log:-1:10:5
    expect_error "FMIN must be >= 0" $v $q $ex --grid lin:-1:10:5
    expect_error "with finite numbers" $v $q $ex --grid log:1:inf:5
    expect_error "with finite numbers" $v $q $ex --grid log:nan:10:5
    expect_error "with finite numbers" $v $q $ex --grid log:1:10:5x
    expect_error "expected log:FMIN:FMAX:N" $v $q $ex --grid log:1:10
    expect_error "must start with 'log:' or 'lin:'" $v $q $ex --grid exp:1:10:5
    }
done

# ---- inputs, outputs, speeds, roads -------------------------------------------
for v in $iverbs; do
    case $v in sweep) ex="--param ksf=20000,25000";; compare) ex="-s csf=1000 -s csf=3000";; *) ex="";; esac
    io=--input; [ $v = compare ] && io=--inputs
    # shellcheck disable=SC2086
    {
    expect_error "--input road on a half car needs --speed V (m/s)" $v $h $ex $io road
    expect_error "--speed '0': must be a number > 0" $v $h $ex $io road --speed 0
    expect_error "--speed '-3': must be a number > 0" $v $h $ex $io road --speed -3
    expect_error "--speed 'nan': must be a number > 0" $v $h $ex $io road --speed nan
    expect_error "--speed 'fast': must be a number > 0" $v $h $ex $io road --speed fast
    expect_error "--speed '1e-300': must be a number > 0 (m/s), from 0.001 to 1000" $v $h $ex $io road --speed 1e-300
    expect_error "--speed '1e9': must be a number > 0 (m/s), from 0.001 to 1000" $v $h $ex $io road --speed 1e9
    expect_error "option --speed needs a value" $v $h $ex $io road --speed
    expect_error "--input 'fl': not an input of this half model" $v $h $ex $io fl
    expect_error "--input 'force:zs': not an input of this half model" $v $h $ex $io force:zs
    expect_error "unknown output 'zz' for this model (did you mean 'z'?)" $v $h $ex $io f --outputs z,zz
    expect_error "--outputs: unknown output 'pitch_accel'" $v $h $ex $io f --outputs pitch_accel
    expect_error "trailing comma" $v $h $ex $io f --outputs z,
    expect_error "empty or overlong name" $v $h $ex $io f --outputs ,z
    expect_error "--outputs: empty list" $v $h $ex $io f --outputs ""
    }
done
expect_error "--format 'json': expected 'table' or 'csv'" frf $q --format json
expect_error "--shard 'x': expected i/n" frf $q --shard x
expect_error "--shard '3/2': i must be from 1 to 2" frf $q --shard 3/2
expect_error "closed forms exist for the quarter car only" transmissibility $h
expect_error "unexpected argument" modes $q $h
expect_error "--road ROAD is required" comfort $q --speed 20
expect_error "--speed V (m/s) is required" comfort $q --road iso8608:C
expect_error "unknown ISO 8608 class 'Z' (valid: A B C D E F G H)" comfort $q --road iso8608:Z --speed 20
expect_error "unknown ISO 8608 class ''" comfort $q --road iso8608: --speed 20
expect_error "unknown road kind 'gravel'" comfort $q --road gravel --speed 20
expect_error "missing 'wavelength'" comfort $q --road sine:amp=0.01 --speed 20
expect_error "'amp' needs a positive finite number" comfort $q --road sine:amp=0,wavelength=5 --speed 20
expect_error "'wavelength' needs a positive finite number" comfort $q --road sine:amp=0.01,wavelength=-5 --speed 20
expect_error "--speed '0': '0' must be a number > 0" comfort $q --road iso8608:C --speed 0
expect_error "must be a number > 0 (m/s), from 0.001 to 1000" comfort $q --road iso8608:C --speed 1e-300
expect_error "STOP must be a number > 0 (m/s), from 0.001 to 1000" comfort $h --road iso8608:C --speed 1:1e9:3
expect_error "COUNT must be a whole number from 2 to 10000" comfort $q --road iso8608:C --speed 1:2:1e6
expect_error "empty item in the list" comfort $q --road iso8608:C --speed 1,,2
expect_error "--json and --format csv exclude each other" comfort $q --road iso8608:C --speed 20 --json --format csv
expect_error "no --param KEY=SPEC given" sweep $q
expect_error "unknown parameter 'kss' for a quarter model (did you mean 'ks'?)" sweep $q --param kss=1,2
expect_error "count must be a whole number from 1 to 100000000" sweep $q --param ms=1:2:1e9
expect_error "ms = -1: $q: key 'ms': must be > 0 (got -1)" sweep $q --param ms=-1,2
expect_error "--road goes with --summary" sweep $q --param ms=300 --road iso8608:C
expect_error "unknown ISO 8608 class 'Q'" sweep $q --param zeta=0.3 --summary --road iso8608:Q --speed 3
expect_error "settings A and B are identical" compare $q
expect_error "-s cs given 3 times" compare $q -s cs=1 -s cs=2 -s cs=3
expect_error "A is a quarter model and B a half model" compare $q $h
expect_error "--format csv needs --table" compare $q -s cs=1 -s cs=2 --format csv
expect_error "$q: key 'cs': must be >= 0 (got -1) (after -s overrides)" compare $q --a cs=-1 --b cs=2

# ---- MEASURED files (diagnose) ------------------------------------------------
{ echo "$hdr"; rows | sed '5s/ [^ ]*$//'; } >"$t/m_cols.txt"
{ echo "$hdr"; rows | sed '5s/$/ 7/'; } >"$t/m_cols2.txt"
{ echo "# f_hz road_amp_m output amp phase_deg h4_amp"; rows | sed 's/$/ 0/'; } >"$t/m_unkcol.txt"
{ echo "$hdr"; rows | sed '3s/zs_acc/zz_acc/'; } >"$t/m_unkout.txt"
{ echo "$hdr"; rows | awk 'NR == 4 { $4 = 0 } 1'; } >"$t/m_zeroamp.txt"
{ echo "$hdr"; rows | awk 'NR == 4 { $4 = -0.1 } 1'; } >"$t/m_negamp.txt"
{ echo "$hdr"; rows | awk 'NR == 4 { $2 = 0 } 1'; } >"$t/m_zeroroad.txt"
{ echo "$hdr"; rows | awk 'NR == 4 { $1 = -1 } 1'; } >"$t/m_negf.txt"
{ echo "$hdr"; rows | awk 'NR == 4 { $1 = "1e9" } 1'; } >"$t/m_bigf.txt"
{ echo "$hdr"; rows | awk 'NR == 4 { $1 = "1e-300" } 1'; } >"$t/m_tinyf.txt"
{ echo "$hdr"; rows; rows | sed -n 7p; } >"$t/m_dup.txt"
{ echo "$hdr"; rows | head -3; } >"$t/m_few.txt"
{ echo "$hdr"; rows | awk 'NR == 4 { $4 = "nan" } 1'; } >"$t/m_nanamp.txt"
{ echo "$hdr"; rows | awk 'NR == 9 { $1 = "NaN" } 1'; } >"$t/m_nanf.txt"
{ echo "$hdr"; rows | awk 'NR == 4 { $4 = "inf" } 1'; } >"$t/m_infamp.txt"
{ echo "$hdr"; rows | awk 'NR == 4 { $5 = "12deg" } 1'; } >"$t/m_junk.txt"
{ echo "# f_hz road_amp_m amp phase_deg"; rows | cut -d' ' -f1,2,4,5; } >"$t/m_noout.txt"
{ echo "# f_hz road_amp_m output output amp"; rows; } >"$t/m_twice.txt"
{ echo "$hdr"; } >"$t/m_hdronly.txt"
{ echo "$hdr"; rows | head -3; printf '2 0.002 zs_acc 0.1\000 5\n'; } >"$t/m_nul.txt"
{ echo "$hdr"; printf '1 0.002 zs_acc '; awk 'BEGIN { for (i = 0; i < 5000; i++) printf "1" }'; echo ' 0'; } >"$t/m_long.txt"
: >"$t/m_empty.txt"
D="diagnose $q"
expect_error "$t/m_cols.txt:6: 4 columns, expected 5" $D "$t/m_cols.txt"
expect_error "$t/m_cols2.txt:6: more than 5 columns, expected 5" $D "$t/m_cols2.txt"
expect_error "$t/m_unkcol.txt:1: column 'h4_amp': unknown column (did you mean 'h2_amp'?)" $D "$t/m_unkcol.txt"
expect_error "$t/m_unkout.txt:4: column 'output': unknown output 'zz_acc' for this model (did you mean 'zs_acc'?)" $D "$t/m_unkout.txt"
expect_error "$t/m_zeroamp.txt:5: column 'amp': must be > 0 (got 0)" $D "$t/m_zeroamp.txt"
expect_error "$t/m_negamp.txt:5: column 'amp': must be > 0 (got -0.1)" $D "$t/m_negamp.txt"
expect_error "$t/m_zeroroad.txt:5: column 'road_amp_m': must be > 0 (got 0)" $D "$t/m_zeroroad.txt"
expect_error "$t/m_negf.txt:5: column 'f_hz': must be > 0 (got -1)" $D "$t/m_negf.txt"
expect_error "$t/m_bigf.txt:5: column 'f_hz': 1e9 Hz is outside the range" $D "$t/m_bigf.txt"
expect_error "$t/m_tinyf.txt:5: column 'f_hz': 1e-300 Hz is outside the range" $D "$t/m_tinyf.txt"
expect_error "$t/m_dup.txt:26: duplicated test point" $D "$t/m_dup.txt"
expect_error "$t/m_few.txt: 3 rows; the fit needs at least" $D "$t/m_few.txt"
expect_error "$t/m_nanamp.txt:5: column 'amp': value 'nan' is not finite" $D "$t/m_nanamp.txt"
expect_error "$t/m_nanf.txt:10: column 'f_hz': value 'NaN' is not finite" $D "$t/m_nanf.txt"
expect_error "$t/m_infamp.txt:5: column 'amp': value 'inf' is not finite" $D "$t/m_infamp.txt"
expect_error "$t/m_junk.txt:5: column 'phase_deg': trailing text" $D "$t/m_junk.txt"
expect_error "$t/m_noout.txt:1: column 'output': required but not named" $D "$t/m_noout.txt"
expect_error "$t/m_twice.txt:1: column 'output': named twice" $D "$t/m_twice.txt"
expect_error "$t/m_hdronly.txt: no data rows" $D "$t/m_hdronly.txt"
expect_error "$t/m_empty.txt: no data rows" $D "$t/m_empty.txt"
expect_error "$t/m_nul.txt:5: NUL byte" $D "$t/m_nul.txt"
expect_error "$t/m_long.txt:2: line longer than" $D "$t/m_long.txt"
expect_error "$t/garbage.car" $D "$t/garbage.car"
expect_error "$t/none.txt: cannot open" $D "$t/none.txt"
expect_error "$t/dir.car: cannot read" $D "$t/dir.car"
expect_error "no MEASURED file given" $D
expect_error "--candidates: unknown effect 'frictoin_body' (did you mean 'friction_body'?)" $D "$t/meas.txt" --candidates frictoin_body
expect_error "--candidates: trailing comma" $D "$t/meas.txt" --candidates none,
expect_error "option --table needs a value" $D "$t/meas.txt" --table
expect_error "meas.txt:1: column 'input': required for a half car" diagnose $h "$t/meas.txt"
# time series of half and full cars: one road column per wheel pad
padts() { echo "# $1"; awk -v n="$(($(echo "$1" | wc -w) - 1))" 'BEGIN { for (k = 0; k < 100; k++) { printf "%.3f", 0.01 * k; for (i = 0; i < n; i++) printf " %.6g", 0.001 * sin(0.3 * k + i); printf "\n" } }'; }
padts "t zr z pitch" >"$t/p_zr.ts"
padts "t zr_f z pitch" >"$t/p_miss.ts"
padts "t zr_fl zr_r z" >"$t/p_other.ts"
padts "t zr_f zr_r" >"$t/p_noout.ts"
padts "t zr_f zr_r zs" >"$t/p_unk.ts"
padts "t zr_fl zr_fr zr_rl zr_rr roll" >"$t/p_full.ts"
padts "t zr_f zs_acc" >"$t/p_quarter.ts"
expect_error "$t/p_zr.ts:1: column 'zr': a half car has one road column per wheel pad: zr_f zr_r" diagnose $h "$t/p_zr.ts"
expect_error "$t/p_miss.ts:1: column 'zr_r': missing (a half car has one road column per wheel pad: zr_f zr_r)" diagnose $h "$t/p_miss.ts"
expect_error "$t/p_other.ts:1: column 'zr_fl': not a wheel pad of a half car (pads: zr_f zr_r); did you mean 'zr_f'?" diagnose $h "$t/p_other.ts"
expect_error "$t/p_noout.ts:1: the header names no output" diagnose $h "$t/p_noout.ts"
expect_error "$t/p_unk.ts:1: column 'zs': unknown output for this model (did you mean 'z'?)" diagnose $h "$t/p_unk.ts"
expect_error "$t/p_miss.ts:1: column 'zr_f': not a wheel pad of a full car" diagnose $f "$t/p_miss.ts"
expect_error "$t/p_quarter.ts:1: column 'zr_f': a wheel pad's road; a quarter car has one road column, 'zr'" diagnose $q "$t/p_quarter.ts"
expect_error "$t/p_quarter.ts:1: column 'zr_f': a wheel pad's road" extract $q "$t/p_quarter.ts"
expect_error "$t/p_full.ts: a full car's record (one road per wheel pad): extract reads quarter-car time series" extract $f "$t/p_full.ts"

# ---- rig options and damper tables ------------------------------------------------
R="rig $q --freqs 2 --amps 0.002"
expect_error "--freqs: '0' is not a number > 0" rig $q --freqs 0
expect_error "--amps: '-1' is not a number > 0" rig $q --amps -1
expect_error "--outputs: unknown output 'travle' (did you mean 'travel'?)" rig $q --freqs 2 --outputs travle
expect_error "unknown" rig $q --freqs 2 --effect frictoin_body:F=5
expect_error "--damper-table: quarter car only (this is a half car)" rig $h --freqs 2 --damper-table x.tab
expect_error "give --grid or --freqs, not both" rig $q --freqs 2 --grid log:1:2:3
expect_error "--seed '-1': must be a non-negative integer" $R --seed -1
printf -- '-1 -2000\n0 0\n1\n' >"$t/t_one.txt"
printf -- '-1 -2000\n0 0 5\n' >"$t/t_three.txt"
printf -- '-1 -2000\n1 1500\n0 0\n' >"$t/t_unsorted.txt"
printf -- '-1 -2000\n0 0\n0 10\n' >"$t/t_dupv.txt"
printf -- '-1 -2000\n0 100\n1 50\n' >"$t/t_fall.txt"
printf -- '0 0\n' >"$t/t_onerow.txt"
printf -- '-1 -2000\n0 x\n' >"$t/t_nan.txt"
printf -- '-1 -2000\n0 nan\n1 1e3\n' >"$t/t_nan2.txt"
printf -- '-1 -2000\n0 0\n1 1e13\n' >"$t/t_huge.txt"
printf -- '-2 -1000\n-1 -1000\n1 1000\n2 1000\n' >"$t/t_flat.txt"
: >"$t/t_empty.txt"
expect_error "$t/t_one.txt:3: one number; want two columns" $R --damper-table "$t/t_one.txt"
expect_error "$t/t_three.txt:2: more than two columns" $R --damper-table "$t/t_three.txt"
expect_error "$t/t_unsorted.txt:3: velocity 0 not above the previous row's 1" $R --damper-table "$t/t_unsorted.txt"
expect_error "$t/t_dupv.txt:3: velocity 0 not above" $R --damper-table "$t/t_dupv.txt"
expect_error "$t/t_fall.txt:3: force 50 below the previous row's 100" $R --damper-table "$t/t_fall.txt"
expect_error "$t/t_onerow.txt: needs at least 2 rows" $R --damper-table "$t/t_onerow.txt"
expect_error "$t/t_empty.txt: needs at least 2 rows" $R --damper-table "$t/t_empty.txt"
expect_error "$t/t_nan.txt:2: force column: value 'x' is not a number" $R --damper-table "$t/t_nan.txt"
expect_error "$t/t_nan2.txt:2: force column: value 'nan' is not finite" $R --damper-table "$t/t_nan2.txt"
expect_error "$t/t_huge.txt:3: force column: magnitude must be <=" $R --damper-table "$t/t_huge.txt"
expect_error "must rise strictly with v" $R --damper-table "$t/t_flat.txt" --effect damper_topmount:kb=1e5
expect_error "$t/garbage.car: binary file" $R --damper-table "$t/garbage.car"
expect_error "$t/dir.car: cannot read" $R --damper-table "$t/dir.car"
expect_error "$t/none.txt: cannot open" $R --damper-table "$t/none.txt"
expect_error "option --damper-table needs a value" $R --damper-table


# ---- diagnose --batch: every line checked before any case runs ---------------
c=tests/data/cases; tm="$c/tire_damping/model.car $c/tire_damping/measured.tsv"
good="$tm --candidates none,param_cs"
L="$t/batch.txt"
bl() { { echo "# a comment"; echo "$good"; echo; echo "$1"; } >"$L"; }   # the bad line is line 4
bl "$tm --candidate none"
expect_error "$L:4: unknown option '--candidate' (did you mean '--candidates'?)" diagnose --batch "$L"
bl "$c/tire_damping/model.car $t/none.tsv"
expect_error "$L:4: $t/none.tsv: cannot open" diagnose --batch "$L"
bl "$t/none.car $c/tire_damping/measured.tsv"
expect_error "$L:4: $t/none.car: cannot open" diagnose --batch "$L"
bl "$c/tire_damping/model.car $t/m_cols.txt"
expect_error "$L:4: $t/m_cols.txt:6: 4 columns, expected 5" diagnose --batch "$L"
bl "$tm -s cs=-5"
expect_error "$L:4: $c/tire_damping/model.car: key 'cs': must be >= 0" diagnose --batch "$L"
bl "$tm --candidates none,tire_dampng"
expect_error "$L:4: --candidates: unknown effect 'tire_dampng' (did you mean 'tire_damping'?)" diagnose --batch "$L"
bl "$c/fourposter_ksr/model.car $c/fourposter_ksr/measured.tsv --candidates param_kxr"
expect_error "$L:4: --candidates: 'param_kxr' is not an effect of this full car (did you mean 'param_ksr'?)" diagnose --batch "$L"
bl "$c/halfcar_drop/model.car $c/halfcar_drop/drop_20mm.ts --holdout $t/none.ts"
expect_error "$L:4: $t/none.ts: cannot open" diagnose --batch "$L"
bl "$c/halfcar_drop/model.car $c/halfcar_drop/drop_20mm.ts --holdout-table $t/h.dat"
expect_error "$L:4: --holdout-table needs --holdout DATA" diagnose --batch "$L"
bl "$c/halfcar_drop/model.car $c/halfcar_drop/drop_20mm.ts --holdout $c/halfcar_drop/drop_20mm.ts"
expect_error "$L:4: $c/halfcar_drop/drop_20mm.ts: given both as a fit record and as --holdout" diagnose --batch "$L"
awk '/^# t /{NF--; print; next} /^#/{print; next} {NF--; print}' $c/halfcar_drop/drop_20mm.ts >"$t/drop_cut.ts"
bl "$c/halfcar_drop/model.car $c/halfcar_drop/drop_40mm.ts $t/drop_cut.ts"
expect_error "$L:4: $t/drop_cut.ts: other columns than $c/halfcar_drop/drop_40mm.ts" diagnose --batch "$L"
bl "$tm -j 0"
expect_error "$L:4: -j '0': must be a whole number from 1 to 256" diagnose --batch "$L"
for w in --json --shard=1/2 --batch --help; do
    bl "$tm $w"
    expect_error "$L:4: ${w%%=*} applies to the whole batch: give it on the command line" diagnose --batch "$L"
done
bl "$c/tire_damping/model.car"
expect_error "$L:4: no MEASURED file given" diagnose --batch "$L"
{ echo "$tm --candidate none"; echo "$good"; echo "$tm --mode stepd"; } >"$L"
expect_error "$L:1: unknown option '--candidate'" diagnose --batch "$L"
grep -qF "$L:3: --mode 'stepd'" "$tmp/err" && ok || bad "diagnose --batch: not every bad line reported: $(cat "$tmp/err")"
echo "$good" >"$L"
for sh in 0/3 4/3 3 x/2 1/0; do expect_error "--shard '$sh'" diagnose --batch "$L" --shard $sh; done
expect_error "unknown option '--shrd' (did you mean '--shard'?)" diagnose --batch "$L" --shrd 1/2
expect_error "--shard i/n applies to --batch LIST" diagnose $tm --shard 1/2
expect_error "--batch: --table names a file of one case" diagnose --batch "$L" --table "$t/x.dat"
expect_error "--batch: '$q': MODEL and DATA come from the lines of the list" diagnose --batch "$L" $q
expect_error "--batch $t/none.txt: cannot open" diagnose --batch "$t/none.txt"
expect_error "option --batch needs a value" diagnose --batch
printf '# only comments\n\n   # and blanks\n' >"$L"
expect_error "$L: no diagnoses (every line blank or a comment)" diagnose --batch "$L"
awk 'BEGIN { printf "x "; for (i = 0; i < 70000; i++) printf "y"; print "" }' >"$L"
expect_error "$L:1: line longer than 65536 bytes" diagnose --batch "$L"
# a case that fails only when it runs (its --table cannot be written): the
# others still run, it is marked in the output, and the exit status is 2
{ echo "$good"; echo "$good --table $t/nodir/x.dat"; echo "$good"; } >"$L"
"$bin" diagnose --batch "$L" -j 1 >"$tmp/out" 2>"$tmp/err"; rc=$?
if [ $rc -eq 2 ] && [ "$(grep -c '^# case [123] (' "$tmp/out")" -eq 3 ] &&
   grep -q '^# case 2 failed with exit status 2 ' "$tmp/out" && [ "$(grep -c '^effect: ' "$tmp/out")" -eq 2 ] &&
   grep -qF "$t/nodir/x.dat: cannot write" "$tmp/err" && grep -qF "$L:2: case 2 failed" "$tmp/err"; then ok
else bad "diagnose --batch, a failing case: exit $rc: $(cat "$tmp/err")"; fi
"$bin" diagnose --batch "$L" --json -j 1 >"$tmp/out" 2>/dev/null
if [ "$(sed -n 2p "$tmp/out")" = "{\"batch\": {\"case\": 2, \"list\": \"$L\", \"line\": 2, \"args\": [\"$c/tire_damping/model.car\", \"$c/tire_damping/measured.tsv\", \"--candidates\", \"none,param_cs\", \"--table\", \"$t/nodir/x.dat\"], \"status\": 2}}" ] &&
   [ "$(grep -c '"status": 0}, "gap_before_db": ' "$tmp/out")" -eq 2 ]; then ok
else bad "diagnose --batch --json, a failing case: $(cut -c 1-300 "$tmp/out")"; fi

summary
