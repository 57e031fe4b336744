#!/bin/sh
# Render every example into PNGs (`make plots`):
#     sh scripts/plots.sh [BUILD [OUTDIR]]      (defaults: build, BUILD/plots)
# Run from the repository root. Needs gnuplot (Debian: gnuplot-nox). Each
# model in examples/ gets bode_NAME.png (frf) and modes_NAME.png (modes);
# then the reproductions of README.md "Reproducing the papers". The
# tables the PNGs are drawn from are left in OUTDIR/data/. Exits non-zero
# if any table or PNG could not be made. tests/plots.sh checks the PNGs.
build=${1:-build}
out=${2:-$build/plots}
bin=$build/ridefrf
data=$out/data
command -v gnuplot >/dev/null 2>&1 || { echo "plots.sh: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 2; }
[ -x "$bin" ] || { echo "plots.sh: $bin not built (run make)" >&2; exit 2; }
mkdir -p "$data" || exit 1
fail=0; made=0

# tab FILE CMD...: run ridefrf, table to $data/FILE
tab() {
    f=$1; shift
    "$bin" "$@" >"$data/$f" 2>"$data/$f.err" || { echo "plots.sh: ridefrf $* failed:" >&2; cat "$data/$f.err" >&2; fail=1; return 1; }
}
# png SCRIPT DATAFILE PNGNAME [gnuplot assignments]; each PNG's recipe goes
# to OUTDIR/plots.manifest ('script|data file|png|assignments'), from which
# tests/plots.sh renders the same figures as SVG to read their text
: >"$out/plots.manifest" || exit 1
png() {
    s=$1; d=$2; p=$3; shift 3
    if gnuplot -e "in='$data/$d'; out='$out/$p'; $*" "scripts/$s.gp" 2>"$data/$p.gperr"; then
        echo "  $out/$p"; made=$((made + 1))
        echo "$s|$d|$p|$*" >>"$out/plots.manifest"
    else
        echo "plots.sh: gnuplot scripts/$s.gp for $p failed:" >&2; cat "$data/$p.gperr" >&2; fail=1
    fi
}

echo "examples (frf, modes):"
for car in examples/*.car; do
    name=$(basename "$car" .car)
    kind=$(sed -n 's/^[[:space:]]*model[[:space:]]*=[[:space:]]*\([a-z]*\).*/\1/p' "$car" | head -1)
    case $kind in
        quarter) set -- --outputs zs,zu,travel ;;
        half)    set -- --input road --speed 15 --outputs z,pitch,zu_f,zu_r ;;
        full)    set -- --input fl --outputs z,pitch,roll,zu_fl,travel_fl ;;
        *)       echo "plots.sh: $car: unknown model '$kind'" >&2; fail=1; continue ;;
    esac
    tab "frf_$name.dat" frf "$car" --grid log:0.1:100:600 "$@" && png bode "frf_$name.dat" "bode_$name.png"
    tab "modes_$name.dat" modes "$car" --shapes && png modes "modes_$name.dat" "modes_$name.png"
done

echo "Hegazy and Sharaf (2013) Fig. 2 (zeta = 0.10, 0.15, 0.30, 0.40):"
tab hegazy2013_fig2.dat sweep examples/hegazy2013_rig.car --param zeta=0.10,0.15,0.30,0.40 \
    --outputs zs,zu --grid log:0.2:20:800 &&
{ png sweep hegazy2013_fig2.dat hegazy2013_fig2a_zs.png "output='zs'"
  png sweep hegazy2013_fig2.dat hegazy2013_fig2b_zu.png "output='zu'"; }

# Fig. 3: the paper gives only the masses; ks, kt and zeta are our choice
# (see README.md): ks 40 kN/m, kt 400 kN/m, zeta 0.25 held at every point.
echo "Hegazy and Sharaf (2013) Fig. 3 (ms = 700/800/900, mu = 40/80/120; other values chosen):"
tab hegazy2013_fig3a.dat sweep examples/hegazy2013_rig.car -s ks=40000 -s kt=400000 -s mu=80 \
    --param ms=700,800,900 --param zeta=0.25 --outputs zs,zu --grid log:0.2:20:800 &&
    png sweep hegazy2013_fig3a.dat hegazy2013_fig3a_ms.png "output='zs'"
tab hegazy2013_fig3b.dat sweep examples/hegazy2013_rig.car -s ks=40000 -s kt=400000 -s ms=800 \
    --param mu=40,80,120 --param zeta=0.25 --outputs zs,zu --grid log:0.2:20:800 &&
    png sweep hegazy2013_fig3b.dat hegazy2013_fig3b_mu.png "output='zu'"

echo "Faheem et al. (2006) Fig. 5 (cs = 1000/2000/3000):"
tab faheem2006_fig5.dat sweep examples/rmit_quarter.car --param cs=1000,2000,3000 \
    --outputs zs --grid log:0.1:30:600 &&
    png sweep faheem2006_fig5.dat faheem2006_fig5.png "db=1"

echo "dual-damping paper (2011) Fig. 10-11 (ms, mu, ks, cs trends, body acceleration):"
for spec in fig10a_ms:ms=250,329,400 fig10b_mu:mu=20,31,45 fig11a_ks:ks=16000,23622,32000 \
            fig11b_cs:cs=1000,2000,3000; do
    n=${spec%%:*}; p=${spec#*:}
    tab "dualdamping2011_$n.dat" sweep examples/rmit_quarter.car --param "$p" --outputs zs_acc \
        --grid log:0.3:50:800 && png sweep "dualdamping2011_$n.dat" "dualdamping2011_$n.png"
done
tab dualdamping2011_fig11b_cs_ct0.dat sweep examples/rmit_quarter.car -s ct=0 --param cs=1000,2000,3000 \
    --outputs zs_acc --grid log:0.3:50:800 &&
    png sweep dualdamping2011_fig11b_cs_ct0.dat dualdamping2011_fig11b_cs_ct0.png

echo "Tiwari and Bhavikatti (2020) (hatchback half car, 25 km/h = 6.94444 m/s):"
tab tiwari2020_frf_25kmh.dat frf examples/hatchback_half.car --input road --speed 6.94444444444 \
    --outputs z_acc,pitch_acc,travel_f,travel_r --grid log:0.3:50:600 &&
    png bode tiwari2020_frf_25kmh.dat tiwari2020_frf_25kmh.png
tab tiwari2020_comfort_iso_C.dat comfort examples/hatchback_half.car --road iso8608:C --speed 1:20:39 &&
    png comfort tiwari2020_comfort_iso_C.dat tiwari2020_comfort_iso_C.png "mark=6.94444444444"

echo "Hegazy and Sharaf (2013) rig (25 mm sine, wavelength 1.85 m; paper's RMS values as points):"
cat >"$data/hegazy2013_rig_paper.dat" <<'EOF'
# Hegazy & Sharaf 2013, Figs 12-13 (doc/paper-data.md): speed = f * 1.85 m
# speed_mps value panel label side   (panel 1 sprung, 2 unsprung acceleration)
3.4225 1.49 1 "1.49 sim (1.85 Hz)" 1
5.365  1.50 1 "1.50 sim (2.9 Hz)" 1
3.4225 1.37 1 "1.37 measured" -1
5.365  2.15 1 "2.15 measured" -1
2.553  1.29 2 "1.29 sim (1.38 Hz)" 1
3.4225 2.31 2 "2.31 sim (1.85 Hz)" -1
2.553  1.19 2 "1.19 measured" -1
3.4225 1.71 2 "1.71 measured" 1
EOF
for cs in 950 700; do
    tab "hegazy2013_rig_cs$cs.dat" comfort examples/hegazy2013_rig.car -s cs=$cs \
        --road sine:amp=0.025,wavelength=1.85 --speed 1.8:6.2:45 &&
        png comfort "hegazy2013_rig_cs$cs.dat" "hegazy2013_rig_cs$cs.png" "pts='$data/hegazy2013_rig_paper.dat'"
done

echo "driver's seat (examples/*_seat.car) on ISO 8608 class C and on the measured profile examples/road_class_c.txt:"
tab comfort_psd_sedan_seat_iso_C.dat comfort examples/sedan_full_seat.car --road iso8608:C --speed 20 \
    --at -0.1,0.37 --psd && png psd comfort_psd_sedan_seat_iso_C.dat comfort_psd_sedan_seat_iso_C.png
tab comfort_psd_hatchback_seat_profile.dat comfort examples/hatchback_half_seat.car \
    --road profile:examples/road_class_c.txt --speed 20 --at -0.35 --psd &&
    png psd comfort_psd_hatchback_seat_profile.dat comfort_psd_hatchback_seat_profile.png
tab comfort_seat_sedan_iso_C.dat comfort examples/sedan_full_seat.car --road iso8608:C --speed 5:35:16 \
    --at -0.1,0.37 && png seat comfort_seat_sedan_iso_C.dat comfort_seat_sedan_iso_C.png
tab comfort_seat_sedan_profile.dat comfort examples/sedan_full_seat.car --road profile:examples/road_class_c.txt \
    --speed 10:35:11 --at -0.1,0.37 && png seat comfort_seat_sedan_profile.dat comfort_seat_sedan_profile.png

echo "diagnose (virtual rig with body friction F = 40 N, 1 % noise):"
tab diagnose_measured.dat rig examples/hegazy2013_rig.car --effect friction_body:F=40 \
    --amps 0.01,0.02,0.03 --noise 0.01,0.5 --grid log:0.5:20:20 &&
tab diagnose_report.txt diagnose examples/hegazy2013_rig.car "$data/diagnose_measured.dat" \
    --table "$data/diagnose_friction_body.tab" &&
    png diagnose diagnose_friction_body.tab diagnose_friction_body.png

# the paper's own measured RMS values (examples/hegazy2013/measured.tsv, four
# points at one amplitude) against the rig's model
if [ -f examples/hegazy2013/measured.tsv ]; then
    tab diagnose_hegazy2013_report.txt diagnose examples/hegazy2013_rig.car examples/hegazy2013/measured.tsv \
        --table "$data/diagnose_hegazy2013.tab" &&
        png diagnose diagnose_hegazy2013.tab diagnose_hegazy2013_measured.png \
            "ttl='Hegazy and Sharaf (2013): measured RMS (as fundamentals) against hegazy2013_rig.car'"
fi

# a full car on a four-poster rig: the practice sedan whose rear springs are
# 20 % softer than its model (independent data, tests/data/cases/fourposter_ksr)
echo "four-poster (practice sedan, rear springs 20 % soft):"
fp=tests/data/cases/fourposter_ksr
tab fourposter_ksr_report.txt diagnose $fp/model.car $fp/measured.tsv \
    --table "$data/fourposter_ksr.tab" &&
    png fourposter fourposter_ksr.tab fourposter_ksr_travel_rl.png "output='travel_rl'"

echo "plots.sh: $made PNGs in $out"
[ "$fail" -eq 0 ]
