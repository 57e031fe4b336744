#!/bin/sh
# CLI tests of diagnose: the JSON keys of doc/interface.md §12, the text report, --table,
# --candidates, and every usage error (exit 2, message, empty stdout).
. tests/lib.sh
c=tests/data/cases/tire_damping
lin=none,tire_damping,param_cs,param_kt,damper_topmount   # linear only: fast

"$bin" diagnose $c/model.car $c/measured.tsv --json --candidates $lin >"$tmp/j" 2>"$tmp/e" && ok || bad "json run: $(cat "$tmp/e")"
for key in gap_before_db gap_after_db heldout_gap_before_db heldout_gap_after_db '"gap"' \
           '"output"' f_lo_hz f_hi_hz '"band"' '"effect"' '"params"' '"ranking"'; do
    grep -q "$key" "$tmp/j" && ok || bad "json lacks $key"
done
grep -q '"effect": "tire_damping"' "$tmp/j" && ok || bad "json effect"
if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["effect"]=="tire_damping"; assert abs(d["params"]["ct"]-400)<100; assert d["gap"]["band"]=="wheel_hop"; assert d["heldout_gap_after_db"] < 0.3*d["heldout_gap_before_db"]; assert len(d["ranking"])==5 and d["ranking"][0]["effect"]=="tire_damping"' "$tmp/j" && ok || bad "json content"
else skipped "python3 missing: diagnose JSON content not checked"
fi
"$bin" diagnose $c/model.car $c/measured.tsv --candidates $lin --table "$tmp/t" >"$tmp/txt" && ok || bad "text run"
grep -q '^effect: tire_damping ct = ' "$tmp/txt" && ok || bad "text effect line"
grep -q '^gap is largest in tire_force, band wheel_hop' "$tmp/txt" && ok || bad "text gap line"
[ "$(grep -c '^# index' "$tmp/t")" -eq 12 ] && ok || bad "table blocks (4 outputs x 3 amplitudes)"
grep -v '^#' "$tmp/t" | awk 'NF && NF != 7 {e = 1} END {exit e}' && ok || bad "table columns"
# the text report's gap numbers equal the JSON's
g=$(sed -n 's/^gap before: \([^ ]*\) dB.*/\1/p' "$tmp/txt")
awk -v g="$g" '/"gap_before_db"/ {gsub(/[,]/, ""); d = $2 - g; exit (d < 0 ? -d : d) > 1e-3 * g}' "$tmp/j" && ok || bad "text vs json gap"

# errors
printf '# f_hz road_amp_m output amp\n1 0.01 zs_acc 1\n2 0.01 zs_acc\n' >"$tmp/cols.tsv"
expect_error "cols.tsv:3: 3 columns, expected 4" diagnose $c/model.car "$tmp/cols.tsv"
printf '# f_hz road_amp_m output amp phse_deg\n1 0.01 zs_acc 1 0\n' >"$tmp/col.tsv"
expect_error "column 'phse_deg': unknown column (did you mean 'phase_deg'?)" diagnose $c/model.car "$tmp/col.tsv"
printf '1 0.01 zs_ac 1 0\n' >"$tmp/out.tsv"
expect_error "unknown output 'zs_ac' for this model (did you mean 'zs_acc'?)" diagnose $c/model.car "$tmp/out.tsv"
printf '1 0.01 zs_acc -1 0\n' >"$tmp/neg.tsv"
expect_error "neg.tsv:1: column 'amp': must be > 0" diagnose $c/model.car "$tmp/neg.tsv"
printf '1 0.01 zs_acc 1 0\n2 0.01 zs_acc 1 0\n1 0.01 zs_acc 2 0\n' >"$tmp/dup.tsv"
expect_error "dup.tsv:3: duplicated test point" diagnose $c/model.car "$tmp/dup.tsv"
printf '1 0.01 zs_acc 1 0\n2 0.01 zs_acc 1 0\n' >"$tmp/few.tsv"
expect_error "2 rows; the fit needs at least 4" diagnose $c/model.car "$tmp/few.tsv"
printf '1 0.01 zs_acc nan 0\n' >"$tmp/nan.tsv"
expect_error "column 'amp': value 'nan' is not finite" diagnose $c/model.car "$tmp/nan.tsv"
printf '# f_hz road_amp_m amp\n1 0.01 1\n' >"$tmp/req.tsv"
expect_error "column 'output': required but not named" diagnose $c/model.car "$tmp/req.tsv"
expect_error "cannot open" diagnose $c/model.car "$tmp/missing.tsv"
expect_error "no MEASURED file given" diagnose $c/model.car
expect_error "unknown effect 'frction_body' (did you mean 'friction_body'?)" diagnose $c/model.car $c/measured.tsv --candidates none,frction_body
expect_error "measured.tsv:5: column 'input': required for a half car" diagnose examples/hatchback_half.car $c/measured.tsv
expect_error "unknown option '--jsn' (did you mean '--json'?)" diagnose $c/model.car $c/measured.tsv --jsn

summary
