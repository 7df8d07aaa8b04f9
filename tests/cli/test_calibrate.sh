# tools/calibrate.py runs the three calibration tests and writes the parameter set
# and its report (one iteration on small, coarse, fast specimens).
source "$(dirname "$0")/common.sh"
export DEMCRETE_CACHE="$WORK/cache" DEMCRETE="$DEMCRETE"
/usr/bin/python3 "$SRC/tools/calibrate.py" --out "$WORK/cal" --iterations 1 --threads 1 \
  --set packing.r_min_m=0.00265 --set packing.r_max_m=0.0106 --set specimen.diameter_m=0.08 \
  --set specimen.height_m=0.16 --set specimen.edge_m=0.1 --set specimen.strain_rate_s=10 --set specimen.stop_stress_ratio=0.8 \
  --set simulation.dt_safety=0.5 > "$WORK/cal.txt"
python3 - "$WORK/cal" <<'PY'
import os, sys, tomllib
out = sys.argv[1]
params = tomllib.load(open(os.path.join(out, "calibrated.toml"), "rb"))["concrete"]
assert set(params) == {"interaction_range", "sigma_c1_pa", "cohesion_pa", "eps_c2"}, params
report = open(os.path.join(out, "report.md")).read()
assert "| 0 |" in report and "Best: E = " in report and "f_t = " in report, report
for kind in ("uniaxial-0", "tension-0", "hydrostatic-0"):
    assert os.path.exists(os.path.join(out, kind, "summary.json")), kind
    assert os.path.exists(os.path.join(out, kind, "plots")), kind
print("1 passed, 0 failed")
PY
set +e
/usr/bin/python3 "$SRC/tools/calibrate.py" --out "$WORK/cal" > /dev/null 2> "$WORK/err"
status=$?
set -e
[ "$status" -eq 2 ] && grep -q "^error: .*cal:0: output folder exists" "$WORK/err" || fail "calibrate.py overwrote a folder"
