# Oedometric compression (simulation.type = "oedometric"): the hydrostatic cube
# with its four lateral faces held and its two z faces pushed in at strain_rate_s.
# Kinematics worked out by hand: only the z faces move, so the volumetric strain is
# the axial strain, strain_rate_s * t exactly (the hydrostatic cube's would be
# 1 - (1 - rate t)^3); the mean stress is the mean of the three wall stresses; an
# isotropic packing gives equal stresses on the x and y faces, below the axial one.
# (Stopped and restarted to the same bits: test_checkpoint.sh.)
source "$(dirname "$0")/common.sh"
export DEMCRETE_CACHE="$WORK/cache"
export DEMCRETE_TOOLS="$WORK/no-tools"
rate=20
"$DEMCRETE" run "$SRC/examples/oedometric-slab.toml" --out "$WORK/oed" --quiet --set simulation.vtk_every=-1 \
  --set specimen.edge_m=0.1 --set packing.r_min_m=0.00265 --set packing.r_max_m=0.0106 \
  --set specimen.strain_rate_s=$rate --set simulation.dt_safety=0.4 --set simulation.duration_s=0.001 \
  > /dev/null 2>&1 || fail "oedometric run"
/usr/bin/python3 - "$WORK/oed" "$rate" <<'PY' || fail "oedometric checks"
import csv, json, sys
out, rate = sys.argv[1], float(sys.argv[2])
s = json.load(open(f"{out}/summary.json"))
rows = list(csv.DictReader(open(f"{out}/series.csv")))
failures = []
def check(ok, what):
    if not ok: failures.append(what)
check(s["type"] == "oedometric", f"type {s['type']}")
f = lambda row, k: float(row[k])
for row in rows:
    t, ev = f(row, "t_s"), f(row, "volumetric_strain")
    check(abs(ev - rate * t) <= 1e-9, f"t = {t}: volumetric strain {ev}, expected rate t = {rate * t}")
    sx, sy, sz, p = (f(row, k) for k in ("stress_x_pa", "stress_y_pa", "stress_z_pa", "mean_stress_pa"))
    check(abs(p - (sx + sy + sz) / 3) <= 1e-5 * max(abs(p), 1.0), f"t = {t}: mean stress {p} of {sx}, {sy}, {sz}")
    if sz > 10e6:  # past the first contacts
        check(0 < sx < sz and 0 < sy < sz, f"t = {t}: lateral {sx}, {sy} not below axial {sz}")
        check(abs(sx - sy) <= 0.2 * (sx + sy) / 2, f"t = {t}: lateral stresses {sx} and {sy} differ")
check(f(rows[-1], "volumetric_strain") > 0.019, "the run reached 2 % axial strain")
top = max(rows, key=lambda row: f(row, "mean_stress_pa"))
check(s["max_mean_stress_pa"] >= f(top, "mean_stress_pa") * (1 - 1e-6), "the maximum mean stress")
check(s["axial_stress_at_max_pa"] > s["max_mean_stress_pa"] > s["lateral_stress_at_max_pa"] > 0,
      f"at the maximum: axial {s['axial_stress_at_max_pa']}, mean {s['max_mean_stress_pa']}, lateral {s['lateral_stress_at_max_pa']}")
check(abs(3 * s["max_mean_stress_pa"] - s["axial_stress_at_max_pa"] - 2 * s["lateral_stress_at_max_pa"])
      <= 1e-9 * s["max_mean_stress_pa"], "mean = (axial + 2 lateral) / 3 at the maximum")
check(len(s["tangent_constrained_modulus_by_tenth_pa"]) == 10, "the constrained moduli")
check(abs(s["energy_balance_error_max_abs"]) < 0.02, f"energy balance {s['energy_balance_error_max_abs']}")
for x in failures: print("FAIL:", x)
sys.exit(1 if failures else 0)
PY

echo "oedometric: ok"
