#!/bin/sh
# CLI tests: verbs, formats, every usage error (exit 2, message, empty stdout).
. tests/lib.sh


q=examples/rmit_quarter.car; h=examples/hatchback_half.car; f=examples/sedan_full.car
for m in examples/*.car; do expect_ok modes "$m"; expect_ok frf "$m" --speed 12.5; done
for v in frf modes transmissibility; do expect_ok $v --help; done
# modes --shapes: X_ke is m_jj |x_j|^2 over the sum, from the amplitudes
# (rmit_quarter: ms 329 kg, mu 31 kg, as the file gives them)
"$bin" modes $q --shapes --format csv | awk -F, -v ms="$(sed -n 's/^ms *= *\([0-9.]*\).*/\1/p' $q)" \
    -v mu="$(sed -n 's/^mu *= *\([0-9.]*\).*/\1/p' $q)" 'NR > 1 {
        es = ms * $5 * $5; eu = mu * $7 * $7
        if ((es - eu > 0) != ($9 == "zs") || ($10 - es / (es + eu))^2 > 1e-20 || ($11 - eu / (es + eu))^2 > 1e-20) bad = 1; n++ }
    END { exit bad || n != 2 }' && ok || bad "modes --shapes: X_ke shares"
"$bin" modes examples/sedan_full.car --shapes | awk '!/^#/ { s = 0; for (i = NF - 6; i <= NF; i++) s += $i; if ((s - 1)^2 > 1e-20) bad = 1 } END { exit bad }' &&
    ok || bad "modes --shapes: X_ke sum to 1"
expect_ok --version
# the version line is the header's RIDEFRF_VERSION_STRING
v=$(sed -n 's/^#define RIDEFRF_VERSION_STRING "\(.*\)".*/\1/p' include/ridefrf/version.h)
[ -n "$v" ] && [ "$("$bin" --version)" = "ridefrf $v" ] && ok || bad "--version: '$("$bin" --version)', header '$v'"
# help lists the verbs as --help does; help VERB is VERB --help
"$bin" --help >"$tmp/h1" && "$bin" help >"$tmp/verbs" && cmp -s "$tmp/h1" "$tmp/verbs" && ok || bad "help != --help"
for verb in frf modes transmissibility comfort sweep compare diagnose rig extract; do
    grep -q "^  $verb " "$tmp/verbs" && ok || bad "help does not list $verb"
    "$bin" $verb --help >"$tmp/h1" 2>&1; r1=$?
    "$bin" help $verb >"$tmp/h2" 2>&1; r2=$?
    [ $r1 -eq 0 ] && [ $r2 -eq 0 ] && [ -s "$tmp/h1" ] && cmp -s "$tmp/h1" "$tmp/h2" && ok || bad "help $verb != $verb --help"
done
expect_error "unknown verb 'swep' (did you mean 'sweep'?)" help swep
expect_error "ridefrf help: one verb at most, got 2 words" help frf modes

# transmissibility equals frf --outputs zs,zu to 1e-9 relative
"$bin" transmissibility $q --grid log:0.1:100:300 | grep -v '^#' >"$tmp/t"
"$bin" frf $q --outputs zs,zu --grid log:0.1:100:300 | grep -v '^#' >"$tmp/f"
paste "$tmp/t" "$tmp/f" | awk '
    function rel(a, b) { d = a - b; if (d < 0) d = -d; s = b < 0 ? -b : b; return d / (s > 1e-300 ? s : 1) }
    { for (i = 1; i <= 5; i++) { r = rel($i, $(i + 5)); if (i == 3 || i == 5) r = r * 0; if (r > m) m = r }
      # phases: compare with an absolute tolerance in degrees
      for (i = 3; i <= 5; i += 2) { d = $i - $(i + 5); if (d < 0) d = -d; if (d > 360 - 1e-7) d = 360 - d; if (d > 1e-7) pm = 1 } }
    END { exit (m > 1e-9 || pm || NR != 300) }' && ok || bad "transmissibility != frf"

# CSV: header row, comma-separated, no comments, same numbers as the table
"$bin" frf $q --format csv --grid lin:1:2:3 >"$tmp/c"
head -1 "$tmp/c" | grep -qx 'f_hz,zs_mag,zs_phase_deg,zu_mag,zu_phase_deg' && ok || bad "csv header"
[ "$(wc -l <"$tmp/c")" -eq 4 ] && ok || bad "csv rows"
tail -3 "$tmp/c" >"$tmp/c3"; "$bin" frf $q --grid lin:1:2:3 | grep -v '^#' | tr ' ' ',' | cmp -s - "$tmp/c3" && ok || bad "csv != table"
# binary: header-free float64 records, the table's numbers unrounded; the
# layout and a gnuplot line on stderr; shards concatenate to the whole
"$bin" frf $q --format binary --grid lin:1:2:3 >"$tmp/b" 2>"$tmp/be"
[ "$(wc -c <"$tmp/b")" -eq $((3 * 5 * 8)) ] && ok || bad "binary size"
grep -qF "binary format='%5double' using 1:2" "$tmp/be" && grep -qF 'f_hz zs_mag zs_phase_deg zu_mag zu_phase_deg' "$tmp/be" && ok || bad "binary note"
od -A n -v -t f8 "$tmp/b" | tr -s ' \n' '\n\n' | grep . >"$tmp/bv"
"$bin" frf $q --grid lin:1:2:3 | grep -v '^#' | tr -s ' ' '\n' >"$tmp/tv"
paste "$tmp/bv" "$tmp/tv" | awk '{ d = $1 - $2; if (d < 0) d = -d; s = $2 < 0 ? -$2 : $2; if (d > 1e-11 * s + 1e-300) e = 1 } END { exit e || NR != 15 }' && ok || bad "binary != table"
"$bin" frf $f --format binary --grid log:0.1:100:1000 >"$tmp/b0" 2>/dev/null
for i in 1 2 3; do "$bin" frf $f --format binary --grid log:0.1:100:1000 --shard $i/3 2>/dev/null; done | cmp -s - "$tmp/b0" && ok || bad "binary shards"
# the last comment line names the columns; phases in (-180, 180]
"$bin" frf $h --input road --speed 7 --outputs z,pitch_acc,tire_force_r --grid log:0.1:50:200 >"$tmp/h"
grep '^#' "$tmp/h" | tail -1 | grep -qx '# f_hz z_mag z_phase_deg pitch_acc_mag pitch_acc_phase_deg tire_force_r_mag tire_force_r_phase_deg' && ok || bad "header"
grep -v '^#' "$tmp/h" | awk '{for (i = 3; i <= NF; i += 2) if ($i <= -180 || $i > 180) e = 1} END {exit e || NR != 200}' && ok || bad "phase range"
# force input per newton, 0 Hz limit 1/k for a body force on the quarter car: 1/ks + 1/kt
"$bin" frf $q --input force:zs --outputs zs --grid lin:0:1:2 | grep -v '^#' | head -1 |
    awk '{w = 1/23622 + 1/212108; d = $2 - w; exit (d < 0 ? -d : d) > 1e-12 * w}' && ok || bad "force static"
# actuator input (a force pair body/wheel): 0 Hz travel 1/ks, wheel still; units per N
"$bin" frf $q --input actuator --outputs travel,zu --grid lin:0:1:2 | grep -v '^#' | head -1 |
    awk '{w = 1/23622; d = $2 - w; exit (d < 0 ? -d : d) > 1e-12 * w || $4 > 1e-15}' && ok || bad "actuator static"
"$bin" frf $f --input actuator_rl --outputs travel_rl --grid lin:1:2:2 | grep -q '^# units: f_hz Hz; travel_rl_mag m/N' && ok || bad "actuator units"
expect_error "--input 'actuator_fl': not an input of this half model" frf $h --input actuator_fl
expect_error "--input 'actuator': not an input of this full model" frf $f --input actuator
# overrides are applied and echoed
"$bin" frf $q -s cs=1000 --grid lin:1:1.5:2 | grep -q '^# override: cs=1000' && ok || bad "override echo"
[ "$("$bin" frf $q -s cs=1000 --grid lin:1:1.5:2 | tail -1)" != "$("$bin" frf $q --grid lin:1:1.5:2 | tail -1)" ] && ok || bad "override has effect"

# usage errors
expect_error "unknown verb 'frq' (did you mean 'frf'?)" frq $q
expect_error "unknown option '--gird' (did you mean '--grid'?)" frf $q --gird log:1:2:3
expect_error "option --grid needs a value" frf $q --grid
expect_error "no MODEL file given" frf
expect_error "cannot open" frf "$tmp/none.car"
expect_error "unknown key for a quarter model (did you mean 'ks'?)" frf $q -s ksx=1
expect_error "N must be a whole number from 2" frf $q --grid log:1:10:1
expect_error "N must be a whole number from 2" frf $q --grid log:1:10:0
expect_error "N must be a whole number from 2" frf $q --grid log:1:10:1e9
expect_error "FMIN must be below FMAX" frf $q --grid lin:10:1:5
expect_error "FMIN must be > 0 on a log grid" frf $q --grid log:0:10:5
expect_error "must start with 'log:' or 'lin:'" frf $q --grid exp:1:10:5
expect_error "expected log:FMIN:FMAX:N" frf $q --grid log:1:10
expect_error "needs --speed" frf $h --input road
expect_error "--speed '-3': must be a number > 0" frf $h --input road --speed -3
expect_error "not an input of this half model" frf $h --input fl
expect_error "not an input of this full model" frf $f --input force:zs
expect_error "unknown output 'zz' for this model (did you mean 'z'?)" frf $h --input f --outputs z,zz
expect_error "trailing comma" frf $q --outputs zs,
expect_error "--format 'json': expected 'table' or 'csv'" frf $q --format json
expect_error "-j '0': must be a whole number from 1 to 256" frf $q -j 0
RIDEFRF_THREADS=two expect_error "RIDEFRF_THREADS 'two': must be a whole number" frf $q

# -j N: blocks of 512 rows computed and formatted on N threads, the output
# byte-identical to one thread (table, csv, binary, a shard; 2 to 9 blocks)
for args in "$f --input fl --grid log:0.1:100:4600" "$h --input road --speed 12 --grid lin:0.5:30:1025 --format csv" \
            "$f --input fr --grid log:1:50:3000 --format binary" "$q --grid log:0.1:100:5000 --shard 2/3"; do
    # shellcheck disable=SC2086
    $wrap "$bin" frf $args -j 1 >"$tmp/j1" 2>"$tmp/e1" || bad "-j 1: $args"
    for j in 2 3; do
        # shellcheck disable=SC2086
        $wrap "$bin" frf $args -j $j >"$tmp/jn" 2>"$tmp/en" && cmp -s "$tmp/j1" "$tmp/jn" &&
            cmp -s "$tmp/e1" "$tmp/en" && ok || bad "frf -j $j differs from -j 1: $args"
    done
done
expect_error "must be > 0 (got -5) (after -s overrides)" modes $q -s ms=-5
expect_error "closed forms exist for the quarter car only" transmissibility $h
expect_error "unexpected argument" modes $q $h
expect_error "unknown option '--shape' (did you mean '--shapes'?)" modes $q --shape

# a long frf: quiet in pipes, progress on a terminal (util-linux script gives
# stderr one), the table itself the same
# (checksums: the table is ~150 MB)
{ "$bin" frf $q --grid log:0.1:100:2000000 2>"$tmp/err"; echo "rc $?"; } | cksum >"$tmp/long" &&
    [ ! -s "$tmp/err" ] && ok || bad "frf writes to stderr in a pipe"
if command -v script >/dev/null 2>&1; then
    timeout 120 script -qefc "{ $bin frf $q --grid log:0.1:100:2000000 -j 2; echo \"rc \$?\"; } | cksum >$tmp/long2" \
        "$tmp/tty" >/dev/null 2>&1 </dev/null
    grep -q 'ridefrf frf: 2000000/2000000 rows' "$tmp/tty" && ok || bad "frf: no progress on a terminal"
    cmp -s "$tmp/long" "$tmp/long2" && ok || bad "frf: the table differs under a terminal"
else
    bad "script (util-linux) missing: frf progress on a terminal not checked"
fi

summary
