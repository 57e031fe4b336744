#!/bin/sh
# CLI tests for sweep, compare and --shard: sweep blocks against separate frf
# runs, shards concatenated against the whole output, compare's crossovers
# against frf magnitudes, and every usage error (exit 2, message, empty stdout).
. tests/lib.sh

# data rows of block k (0-based; blocks separated by two blank lines)
block() {
    awk -v k="$1" 'BEGIN { b = 0; e = 0 }
        /^$/ { e++; next } { if (e >= 2) b++; e = 0 }
        b == k && !/^#/ { print }' "$2"
}
# shards 1..n of a command concatenated, compared with the unsharded output
shards_equal() {
    n=$1; shift
    "$bin" "$@" >"$tmp/whole" 2>/dev/null || { bad "unsharded run failed: $*"; return; }
    : >"$tmp/cat"
    i=1
    while [ $i -le $n ]; do
        "$bin" "$@" --shard $i/$n >>"$tmp/cat" 2>/dev/null || { bad "shard $i/$n failed: $*"; return; }
        i=$((i + 1))
    done
    cmp -s "$tmp/whole" "$tmp/cat" && ok || bad "shards 1..$n != whole: $*"
}

q=examples/rmit_quarter.car; h=examples/hatchback_half.car; f=examples/sedan_full.car
for v in sweep compare; do expect_ok $v --help; done

# --- sweep blocks equal separate frf -s KEY=value runs, byte for byte ------
grid="log:0.2:60:37"
"$bin" sweep $q --param cs=1000,2385.5,3000 --grid $grid --outputs zs,zs_acc,travel,tire_force >"$tmp/s"
[ "$(grep -c '^# cs = ' "$tmp/s")" -eq 3 ] && ok || bad "sweep: 3 block headers"
grep -qx '# key units: cs N s/m' "$tmp/s" && ok || bad "sweep: key units line"
"$bin" sweep $q --param zeta=0.2,0.3 --param ms=250,300 --grid lin:1:2:2 | grep -qx '# key units: zeta 1; cs N s/m; ms kg' && ok || bad "sweep: key units of a derived key on a grid"
"$bin" sweep $h --input f --param csf,csr=1000,2000 --grid lin:1:2:2 | grep -qx '# key units: csf N s/m; csr N s/m' && ok || bad "sweep: key units of linked keys"
k=0
for cs in 1000 2385.5 3000; do
    grep -q "^# cs = $cs\$" "$tmp/s" && ok || bad "sweep header '# cs = $cs'"
    block $k "$tmp/s" >"$tmp/b"
    "$bin" frf $q -s cs=$cs --grid $grid --outputs zs,zs_acc,travel,tire_force | grep -v '^#' >"$tmp/f"
    cmp -s "$tmp/b" "$tmp/f" && ok || bad "sweep block $k != frf -s cs=$cs"
    k=$((k + 1))
done
# two blank lines between blocks, none inside; the last comment line of a
# block names the columns
awk 'BEGIN{e=0} /^$/ {e++; next} { if (e != 0 && e != 2) bad = 1; e = 0 } END {exit bad}' "$tmp/s" && ok || bad "separators"
grep -A1 '^# cs = 2385.5$' "$tmp/s" | tail -1 | grep -qx '# f_hz zs_mag zs_phase_deg zs_acc_mag zs_acc_phase_deg travel_mag travel_phase_deg tire_force_mag tire_force_phase_deg' && ok || bad "block column line"
# a grid of two on the half car, outer loop first
"$bin" sweep $h --param ksf=20000,31000 --param csr=1200,2570,4000 --input road --speed 7 \
    --grid lin:0.5:20:23 --outputs z_acc,pitch,tire_force_r >"$tmp/g"
k=0
for ksf in 20000 31000; do for csr in 1200 2570 4000; do
    block $k "$tmp/g" >"$tmp/b"
    "$bin" frf $h -s ksf=$ksf -s csr=$csr --input road --speed 7 --grid lin:0.5:20:23 \
        --outputs z_acc,pitch,tire_force_r | grep -v '^#' >"$tmp/f"
    cmp -s "$tmp/b" "$tmp/f" && ok || bad "grid block $k != frf -s ksf=$ksf -s csr=$csr"
    k=$((k + 1))
done; done
grep '^# ksf = ' "$tmp/g" | sed -n 4p | grep -qx '# ksf = 31000; csr = 1200' && ok || bad "grid order/header"
# a range: values with exact doubles agree byte for byte too
"$bin" sweep $q --param kt=150000:250000:5 --grid $grid >"$tmp/r"
block 3 "$tmp/r" >"$tmp/b"
"$bin" frf $q -s kt=225000 --grid $grid | grep -v '^#' | cmp -s - "$tmp/b" && ok || bad "range block != frf"
# derived parameter: the header names the key it set; the block equals frf
# with that key (to the 12 digits it is printed with)
"$bin" sweep $q --param zeta=0.15,0.35 --grid $grid --outputs zs,tire_force >"$tmp/z"
cs=$(sed -n 's/^# zeta = 0.35 (cs = \(.*\))$/\1/p' "$tmp/z")
awk -v cs="$cs" 'BEGIN { w = 0.7 * sqrt(23622 * 329); d = cs - w; exit (d < 0 ? -d : d) > 1e-9 * w }' && ok || bad "zeta=0.35 sets cs=$cs"
block 1 "$tmp/z" >"$tmp/b"
"$bin" frf $q -s cs=$cs --grid $grid --outputs zs,tire_force | grep -v '^#' >"$tmp/f"
paste "$tmp/b" "$tmp/f" | awk '{ for (i = 1; i <= 5; i += 2) { d = $i - $(i + 5); s = $i < 0 ? -$i : $i;
    if ((d < 0 ? -d : d) > 1e-9 * s) e = 1 } } END { exit e || NR != 37 }' && ok || bad "zeta block != frf -s cs"
"$bin" sweep $q --param mass_ratio=8 --grid lin:1:2:2 | grep -q '^# mass_ratio = 8 (mu = 41.125)$' && ok || bad "mass_ratio header"
"$bin" sweep $q --param stiffness_ratio=10 --grid lin:1:2:2 | grep -q '^# stiffness_ratio = 10 (kt = 236220)$' && ok || bad "stiffness_ratio header"
# --log: geometric values
"$bin" sweep $q --param cs=500:4500:3 --log --grid lin:1:2:2 | grep '^# cs = ' | sed 's/# cs = //' | tr '\n' ' ' |
    awk '{ exit !($1 == 500 && $3 == 4500 && ($2 - 1500 < 1e-9 && 1500 - $2 < 1e-9)) }' && ok || bad "--log values"
# CSV: one header row, parameter columns first, rows equal frf's
"$bin" sweep $q --param zeta=0.15,0.35 --grid $grid --outputs zs --format csv >"$tmp/c"
head -1 "$tmp/c" | grep -qx 'zeta,cs,f_hz,zs_mag,zs_phase_deg' && ok || bad "csv header"
[ "$(grep -c '^#' "$tmp/c")" -eq 0 ] && [ "$(grep -c '^$' "$tmp/c")" -eq 0 ] && [ "$(wc -l <"$tmp/c")" -eq 75 ] && ok || bad "csv shape"
grep '^0.35,' "$tmp/c" | cut -d, -f3- >"$tmp/c2"
cut -d, -f1 "$tmp/c2" >"$tmp/c3"
"$bin" frf $q -s cs=$cs --grid $grid --outputs zs --format csv | tail -n +2 | cut -d, -f1 | cmp -s - "$tmp/c3" && ok || bad "csv frequencies"
"$bin" sweep $q --param cs=1000,3000 --grid $grid --outputs zs --format csv | grep '^3000,' | cut -d, -f2- >"$tmp/c4"
"$bin" frf $q -s cs=3000 --grid $grid --outputs zs --format csv | tail -n +2 | cmp -s - "$tmp/c4" && ok || bad "csv rows != frf csv"

# --- summary: peaks equal the frf table's maxima; modes equal 'modes' -------
"$bin" sweep $q --param cs=1000,3000 --summary --grid $grid --outputs zs_acc,travel >"$tmp/m"
grep -q 'blocks, one per' "$tmp/m" && bad "summary header speaks of blocks" || ok
grep '^#' "$tmp/m" | tail -1 | grep -qx '# cs zs_acc_peak zs_acc_peak_f_hz travel_peak travel_peak_f_hz body_fn_hz body_zeta hop_fn_hz hop_zeta' && ok || bad "summary columns"
row=$(grep '^3000 ' "$tmp/m")
"$bin" frf $q -s cs=3000 --grid $grid --outputs zs_acc,travel | grep -v '^#' >"$tmp/f"
want=$(awk '$2 > m { m = $2; f = $1; s = $2 } END { print s, f }' "$tmp/f")
[ "$(echo "$row" | cut -d' ' -f2,3)" = "$want" ] && ok || bad "summary peak '$row' vs '$want'"
"$bin" modes $q -s cs=3000 | grep -v '^#' | head -1 >"$tmp/md"
echo "$row" | awk -v m="$(cat "$tmp/md")" '{ split(m, a, " "); d = $6 - a[2]; exit (d < 0 ? -d : d) > 1e-9 * a[2] || $7 - a[4] > 1e-9 || a[4] - $7 > 1e-9 }' && ok || bad "summary body mode != modes"
"$bin" sweep $f --param csf=1000,3000 --summary --outputs z_acc --grid log:0.5:30:50 --input fl >"$tmp/fm"
awk '!/^#/ { if (!($4 > 1.0 && $4 < 1.4 && $6 > 9 && $6 < 13)) e = 1; n++ } END { exit e || n != 2 }' "$tmp/fm" && ok || bad "full-car body/hop modes"
# comfort columns with --road and --speed equal ridefrf comfort
"$bin" sweep $q --param cs=1500 --summary --outputs zs --road iso8608:C --speed 20 >"$tmp/cf"
grep '^#' "$tmp/cf" | tail -1 | grep -q 'rms_acc rms_acc_wk rms_acc_g band iso2631 rms_travel rms_tire_force_ratio$' && ok || bad "comfort columns"
want=$("$bin" comfort $q -s cs=1500 --road iso8608:C --speed 20 | sed -n 's/^rms_acc_wk: //p')
grep -v '^#' "$tmp/cf" | awk -v w="$want" '{ d = $9 - w; exit (d < 0 ? -d : d) > 1e-9 * w }' && ok || bad "comfort rms_acc_wk != comfort verb"

# --- shards concatenate byte-identically -----------------------------------
for n in 1 2 3 5 7 12; do shards_equal $n sweep $q --param cs=1000:3000:5 --grid log:1:10:7; done
for n in 1 4 13; do shards_equal $n sweep $h --param ksf=20000,31000 --param csr=1200,2570,4000 --grid log:1:10:5 --input f; done
for n in 1 2 3 9; do shards_equal $n sweep $q --param zeta=0.1:0.5:6 --summary --grid log:1:10:20; done
for n in 2 5; do shards_equal $n sweep $q --param cs=1000:3000:4 --format csv --grid log:1:10:3; done
for n in 1 2 3 4 9; do shards_equal $n frf $q --grid log:0.1:100:5; done
for n in 2 3; do shards_equal $n frf $h --grid lin:1:3:11 --input road --speed 8 --format csv; done
"$bin" sweep $q --param cs=1,2 --shard 3/3 --grid lin:1:2:2 >"$tmp/e"; [ $? -eq 0 ] && [ ! -s "$tmp/e" ] && ok || bad "empty shard"
"$bin" sweep $q --param cs=1,2 --shard 2/2 --grid lin:1:2:2 | head -1 | grep -qx '' && ok || bad "shard 2 starts with the separator"
# quiet in pipes even for a long sweep (progress only on a terminal)
"$bin" sweep $q --param cs=1000:3000:40 --grid log:0.1:100:50000 >/dev/null 2>"$tmp/err" && [ ! -s "$tmp/err" ] && ok || bad "sweep writes to stderr in a pipe"
# ... and shown on one (util-linux script gives stderr a terminal)
if command -v script >/dev/null 2>&1; then
    timeout 120 script -qefc "$bin sweep $q --param cs=1000:3000:40 --grid log:0.1:100:50000 -j 2 >/dev/null" \
        "$tmp/tty" >/dev/null 2>&1 </dev/null
    grep -q 'ridefrf sweep: 40/40 points' "$tmp/tty" && ok || bad "no progress on a terminal"
else
    bad "script (util-linux) missing: progress on a terminal not checked"
fi

# --- -j N: curves on N threads, output byte-identical to one thread --------
same_threads() {
    "$bin" "$@" -j 1 >"$tmp/j1" 2>"$tmp/j1e" || { bad "-j 1 failed: $*"; return; }
    for j in 2 3 8; do
        "$bin" "$@" -j $j >"$tmp/jn" 2>"$tmp/jne" || { bad "-j $j failed: $*"; return; }
        cmp -s "$tmp/j1" "$tmp/jn" && cmp -s "$tmp/j1e" "$tmp/jne" && ok || bad "-j $j != -j 1: $*"
    done
    RIDEFRF_THREADS=3 "$bin" "$@" >"$tmp/jn" 2>"$tmp/jne" && cmp -s "$tmp/j1" "$tmp/jn" && ok ||
        bad "RIDEFRF_THREADS=3 != -j 1: $*"
    "$bin" "$@" >"$tmp/jn" 2>"$tmp/jne" && cmp -s "$tmp/j1" "$tmp/jn" && ok || bad "default threads != -j 1: $*"
}
same_threads sweep $q --param cs=500:5000:37 --param ks=15000:30000:3 --grid log:0.5:30:50
same_threads sweep $f --param csf=1500:4000:13 --input fl --grid log:0.5:30:40
same_threads sweep $q --param zeta=0.1:0.5:11 --format csv --grid log:1:10:20
same_threads sweep $q --param cs=500:5000:9 --param ks=15000:30000:2 --summary --road iso8608:C --speed 20
same_threads sweep $h --param csr=0,1000 --input road --speed 8 --grid lin:0.5:20:23   # singular warning
same_threads sweep $q --param cs=500:5000:23 --shard 2/3 --grid log:1:10:7
expect_error "-j '0': must be a whole number from 1 to 256" sweep $q --param cs=1 -j 0
expect_error "-j 'x': must be a whole number" sweep $q --param cs=1 -j x
expect_error "-j '2.5': must be a whole number" sweep $q --param cs=1 -j 2.5
expect_error "option -j needs a value" sweep $q --param cs=1 -j
RIDEFRF_THREADS=-1; export RIDEFRF_THREADS
expect_error "RIDEFRF_THREADS '-1': must be a whole number" sweep $q --param cs=1
unset RIDEFRF_THREADS
RIDEFRF_THREADS=junk "$bin" sweep $q --param cs=1 -j 2 >/dev/null 2>&1 && ok || bad "-j overrides RIDEFRF_THREADS"

# --- compare -------------------------------------------------------------
"$bin" compare $q -s cs=1000 -s cs=3000 >"$tmp/cmp"
"$bin" compare $q --a cs=1000 --b cs=3000 >"$tmp/cmp2"
cmp -s "$tmp/cmp" "$tmp/cmp2" && ok || bad "-s twice != --a/--b"
sed 's/^cs = 2000 .*/cs = 1000/' $q >"$tmp/soft.car"; sed 's/^cs = 2000 .*/cs = 3000/' $q >"$tmp/hard.car"
"$bin" compare "$tmp/soft.car" "$tmp/hard.car" | grep -v '^#' >"$tmp/cmp3"
grep -v '^#' "$tmp/cmp" | cmp -s - "$tmp/cmp3" && ok || bad "two model files != -s twice"
"$bin" compare $q -s ct=0 -s cs=1000 -s cs=3000 | grep -q '^# A: .*ct=0, cs=1000$' && ok || bad "a key given once applies to both"
# every printed crossover: |H_A| = |H_B| there, by separate frf runs
block 0 "$tmp/cmp" | grep -v '^$' >"$tmp/x"
[ "$(wc -l <"$tmp/x")" -ge 6 ] && ok || bad "compare: too few crossovers"
while read -r input role fx below above; do
    case $role in comfort) o=zs_acc;; travel) o=travel;; road_holding) o=tire_force;; esac
    ha=$("$bin" frf $q -s cs=1000 --input $input --outputs $o --grid lin:$fx:$(awk -v f=$fx 'BEGIN{printf "%.12g", 2*f}'):2 | grep -v '^#' | head -1)
    hb=$("$bin" frf $q -s cs=3000 --input $input --outputs $o --grid lin:$fx:$(awk -v f=$fx 'BEGIN{printf "%.12g", 2*f}'):2 | grep -v '^#' | head -1)
    echo "$ha $hb" | awk '{ d = $2 - $5; exit (d < 0 ? -d : d) > 1e-6 * $2 || $1 != $4 }' && ok || bad "crossover $input $role $fx: $ha / $hb"
done <"$tmp/x"
# just below the first road comfort crossover B (hard) wins, above A (soft)
grep -q '^road comfort [0-9.]* B A$' "$tmp/x" && ok || bad "road comfort: hard below, soft above"
# regions: four per input, hard wins comfort below the body mode, soft between
block 1 "$tmp/cmp" >"$tmp/rg"
[ "$(wc -l <"$tmp/rg")" -eq 12 ] && ok || bad "regions: 4 per input"
grep -q '^road below_body .* B [0-9.e+-]* B [0-9.e+-]* B [0-9.e+-]*$' "$tmp/rg" && ok || bad "region 1: hard wins"
grep -q '^road between [^ ]* [^ ]* A -' "$tmp/rg" && ok || bad "region 2: soft wins comfort"
# --table: the envelope is the smaller magnitude, and says which
"$bin" compare $q -s cs=1000 -s cs=3000 --table --grid log:0.5:50:40 >"$tmp/t"
awk '!/^#/ && NF { for (i = 2; i < NF; i += 4) { m = $i < $(i+1) ? $i : $(i+1); w = $i <= $(i+1) ? "A" : "B";
    if ($(i+2) != m || $(i+3) != w) e = 1 }; n++ } END { exit e || n != 120 }' "$tmp/t" && ok || bad "envelope"
block 1 "$tmp/t" >"$tmp/b"
"$bin" frf $q -s cs=1000 --input force:zu --outputs zs_acc --grid log:0.5:50:40 | grep -v '^#' | cut -d' ' -f1,2 >"$tmp/f"
cut -d' ' -f1,2 "$tmp/b" | cmp -s - "$tmp/f" && ok || bad "envelope A column != frf"
expect_ok compare $h -s csf=1500 -s csf=4000
expect_ok compare $f --a csf=1000 --a csr=900 --b csf=3500 --b csr=3000 --speed 15
expect_ok compare $q -s cs=1000 -s cs=3000 --table --format csv

# --- usage errors ----------------------------------------------------------
expect_error "expected KEY=v1,v2,... or KEY=start:stop:count" sweep $q --param cs
expect_error "expected KEY=start:stop:count" sweep $q --param cs=1:2
expect_error "not a finite number" sweep $q --param cs=1,x
expect_error "unknown parameter 'csx' for a quarter model (did you mean 'cs'?)" sweep $q --param csx=1,2
expect_error "(did you mean 'zeta'?)" sweep $q --param zetta=0.2
expect_error "count must be a whole number from 1" sweep $q --param cs=1000:2000:0
expect_error "count must be a whole number from 1" sweep $q --param cs=1000:2000:-2
expect_error "--log needs start and stop > 0" sweep $q --param cs=0:2000:5 --log
expect_error "--log needs start and stop > 0" sweep $q --param ms=-1:200:5 --log
expect_error "zeta is defined for quarter models" sweep $h --param zeta=0.2
expect_error "zeta sets cs, which --param cs also sweeps" sweep $q --param zeta=0.2 --param cs=1
expect_error "ms is swept twice" sweep $q --param ms=1 --param ms=2
expect_error "at most 2 --param options" sweep $q --param ms=1 --param cs=2 --param ks=3
expect_error "no --param KEY=SPEC given" sweep $q
expect_error "ms = -5: examples/rmit_quarter.car: key 'ms': must be > 0 (got -5)" sweep $q --param ms=300,-5
expect_error "mass_ratio = 0: mass_ratio must be > 0" sweep $q --param mass_ratio=3,0
expect_error "--shard '0/3': i must be from 1 to 3" sweep $q --param cs=1 --shard 0/3
expect_error "--shard '4/3': i must be from 1 to 3" sweep $q --param cs=1 --shard 4/3
expect_error "--shard 'junk': expected i/n" sweep $q --param cs=1 --shard junk
expect_error "--shard '1/0': n must be from 1" sweep $q --param cs=1 --shard 1/0
expect_error "--shard '0/3'" frf $q --shard 0/3
expect_error "--shard '4/3'" frf $q --shard 4/3
expect_error "--shard '2.5/3': expected i/n" frf $q --shard 2.5/3
expect_error "option --shard needs a value" frf $q --shard
expect_error "--road goes with --summary" sweep $q --param cs=1 --road iso8608:C --speed 3
expect_error "--road needs --speed" sweep $q --param cs=1 --summary --road iso8608:C
expect_error "unknown option '--parm' (did you mean '--param'?)" sweep $q --parm cs=1
expect_error "unknown output 'zss'" sweep $q --param cs=1 --outputs zss
expect_error "needs --speed" sweep $h --param csf=1 --input road
expect_error "settings A and B are identical" compare $q
expect_error "settings A and B are identical" compare $q -s cs=1000 -s cs=1000
expect_error "-s cs given 3 times" compare $q -s cs=1 -s cs=2 -s cs=3
expect_error "A is a quarter model and B a half model" compare $q $h
expect_error "--format csv needs --table" compare $q -s cs=1 -s cs=2 --format csv
expect_error "unknown option '--tabel' (did you mean '--table'?)" compare $q -s cs=1 -s cs=2 --tabel
expect_error "unexpected argument" compare $q $q $q
expect_error "no MODEL file given" compare -s cs=1 -s cs=2
expect_error "unknown key for a quarter model" compare $q --a csx=1 --b cs=2
expect_error "must be > 0 (got -1)" compare $q -s ms=-1 -s ms=300
expect_error "not an input of this quarter model" compare $q -s cs=1 -s cs=2 --inputs road,force:zz
expect_error "trailing comma" compare $q -s cs=1 -s cs=2 --inputs road,
# the actuator input: static travel 1/ks for each swept ks
"$bin" sweep $q --param ks=20000:30000:2 --input actuator --outputs travel --grid lin:0:1:2 |
    awk '/^# ks = /{k = $4} !/^#/ && NF && $1 == 0 {n++; d = $2 - 1 / k; if (d < 0) d = -d; if (d > 1e-12 / k) e = 1}
         END {exit e || n != 2}' && ok || bad "sweep actuator static"

# linked keys move together: csf takes the values, csr keeps its ratio (1500/1800)
f=examples/sedan_full.car
"$bin" sweep $f --param csf,csr=900,3600 --outputs z_acc,pitch_acc --speed 20 --grid log:0.5:20:7 >"$tmp/lk"
awk '/^# csf,csr = 3600 \(csr = 3000\)$/ { on = 1; next } on && !/^#/ && NF' "$tmp/lk" >"$tmp/b"
"$bin" frf $f -s csf=3600 -s csr=3000 --outputs z_acc,pitch_acc --input road --speed 20 --grid log:0.5:20:7 | grep -v '^#' >"$tmp/f"
[ -s "$tmp/b" ] && cmp -s "$tmp/b" "$tmp/f" && ok || bad "linked block != frf -s csf -s csr"
"$bin" sweep $f --param csf,csr=900,3600 --outputs z_acc --speed 20 --grid log:1:2:2 --format csv | head -1 | grep -q '^csf,csr,f_hz,' &&
    ok || bad "linked csv columns"
# --summary with a seat and a body point gives their comfort, as ridefrf comfort does
seat="-s seat_m=80 -s seat_k=60000 -s seat_c=1200 -s seat_x=0.4 -s seat_y=0.35"
"$bin" sweep $f $seat --param csf,csr=1800 --summary --outputs z_acc --speed 20 --road iso8608:C --at 0.4,0.35 >"$tmp/sm"
"$bin" comfort $f $seat --road iso8608:C --speed 20 --at 0.4,0.35 >"$tmp/cm"
hdr=$(grep '^# csf csr' "$tmp/sm" | sed 's/^# //'); row=$(grep -v '^#' "$tmp/sm")
for key in seat_rms_acc_wk point_rms_acc_wk vtv rms_acc; do
    col=$(echo "$hdr" | tr ' ' '\n' | grep -nx "$key" | cut -d: -f1)
    [ -n "$col" ] && [ "$(echo "$row" | cut -d' ' -f"$col")" = "$(sed -n "s/^$key: //p" "$tmp/cm")" ] &&
        ok || bad "summary $key != comfort"
done
expect_error "--at needs a half or full car" sweep examples/rmit_quarter.car --param cs=1000 --summary --speed 20 --road iso8608:C --at 0.3
# one --at parser with comfort: the same bound and message
expect_error "--at '0.4,120': expected X,Y, numbers in m from the CG (x forward, y left), at most 100 m" sweep $f --param csf=1800 --summary --speed 20 --road iso8608:C --at 0.4,120
expect_error "csr is swept by both" sweep $f --param csf,csr=1,2 --param csr=3 --speed 20
expect_error "linked twice" sweep $f --param csf,csf=1,2 --speed 20

summary
