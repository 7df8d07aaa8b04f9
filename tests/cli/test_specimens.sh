# Fast versions of the calibration tests with the calibrated defaults: the
# calibration cylinder loaded 4 times faster, whose peak and modulus land in a band
# around the calibrated values of docs/calibration.md (f_c 39.6 MPa, E 33.5 GPa on
# the middle half, nu 0.195); the same cylinder (the same cached packing) pulled in
# direct tension, whose elastic modulus and Poisson's ratio must be those of the
# compression (the links are linear and symmetric below their limits, K_n both ways)
# and whose peak must come first (f_t < f_c); and a coarse hydrostatic cube whose
# curve passes its three stages in order.
source "$(dirname "$0")/common.sh"
export DEMCRETE_CACHE="$WORK/cache"
"$DEMCRETE" run "$SRC/examples/uniaxial.toml" --out "$WORK/uni" --quiet --set simulation.vtk_every=-1 \
  --set specimen.strain_rate_s=2 --set simulation.dt_safety=0.5 --set specimen.stop_stress_ratio=0.8
"$DEMCRETE" run "$SRC/examples/hydrostatic.toml" --out "$WORK/hyd" --quiet --set simulation.vtk_every=-1 \
  --set packing.r_min_m=0.00265 --set packing.r_max_m=0.0106 --set specimen.strain_rate_s=20 --set simulation.dt_safety=0.4
"$DEMCRETE" run "$SRC/examples/tension.toml" --out "$WORK/ten" --quiet --set simulation.vtk_every=-1 \
  --set specimen.diameter_m=0.16 --set specimen.height_m=0.32 --set packing.r_min_m=0.00265 --set packing.r_max_m=0.0106 \
  --set specimen.strain_rate_s=0.2 --set simulation.dt_safety=0.5 --set specimen.stop_stress_ratio=0.8
# The packing was cached: a second run reads it back.
"$DEMCRETE" run "$SRC/examples/uniaxial.toml" --out "$WORK/uni2" --set simulation.vtk_every=-1 \
  --set simulation.steps=10 > "$WORK/uni2.txt"
grep -q "read from the cache" "$WORK/uni2.txt" || fail "the packing cache was not reused"
python3 - "$WORK/uni/summary.json" "$WORK/hyd/summary.json" "$WORK/ten/summary.json" <<'PY'
import json, sys
uni, hyd, ten = (json.load(open(p)) for p in sys.argv[1:4])
failures = []
def check(ok, what):
    if not ok: failures.append(what)
check("past the peak" in uni.get("stop_reason", ""), f"uniaxial ran past its peak: {uni.get('stop_reason')}")
check(33e6 <= uni["peak_stress_pa"] <= 45e6, f"f_c {uni['peak_stress_pa']/1e6:.1f} MPa in [33, 45]")
check(28e9 <= uni["young_modulus_pa"] <= 38e9, f"E {uni['young_modulus_pa']/1e9:.1f} GPa in [28, 38]")
check(0.15 <= uni["poisson_ratio"] <= 0.25, f"nu {uni['poisson_ratio']:.3f} in [0.15, 0.25]")
check(0 < uni["strain_at_peak"] < 0.01, "strain at peak")
check(0.45 * uni["specimen"]["height_m"] < uni["gauge_length_m"] < 0.55 * uni["specimen"]["height_m"], "gauge: the middle half")
# Clamped ends: the DEs within 2 R_max of either end face, a share of the DEs close
# to the share of the height they take (2 x 2 x 10.6 mm of 320 mm: 13 %).
share = uni["specimen"]["clamped_des"] / uni["packing"]["n_des"]
check(uni["specimen"]["ends"] == "clamped" and 0.09 < share < 0.17, f"clamped share {share:.3f}")
check(abs(uni["energy_balance_error_max_abs"]) < 0.02, f"uniaxial energy balance {uni['energy_balance_error_max_abs']:.3g}")
check(ten["type"] == "tension" and "past the peak" in ten.get("stop_reason", ""), f"tension ran past its peak: {ten.get('stop_reason')}")
check(ten["packing"]["n_des"] == uni["packing"]["n_des"], "tension and compression on the same packing")
check(abs(ten["young_modulus_pa"] / uni["young_modulus_pa"] - 1) < 0.05,
      f"E in tension {ten['young_modulus_pa']/1e9:.2f} GPa = in compression {uni['young_modulus_pa']/1e9:.2f} GPa within 5 %")
check(abs(ten["poisson_ratio"] - uni["poisson_ratio"]) < 0.02, f"nu in tension {ten['poisson_ratio']:.3f} = in compression {uni['poisson_ratio']:.3f}")
check(0 < ten["tensile_strength_pa"] < 0.5 * uni["peak_stress_pa"], f"f_t {ten['tensile_strength_pa']/1e6:.2f} MPa below half of f_c")
check(ten["strain_at_peak"] < uni["strain_at_peak"], "the tension peak comes at a smaller strain")
k = hyd["tangent_bulk_modulus_by_tenth_pa"]
soft = min(range(len(k)), key=lambda i: k[i])
check(0 < soft < len(k) - 1, f"the softest stage is in the middle: tangent moduli {k}")
check(k[0] > 1.5 * k[soft], f"elastic stage stiffer than compaction: {k}")
check(k[-1] > 2.0 * k[soft], f"stiffening after compaction: {k}")
check(hyd["max_mean_stress_pa"] >= 0.99 * 650e6, f"reached 650 MPa: {hyd['max_mean_stress_pa']/1e6:.0f}")
check(0 < hyd["permanent_volumetric_strain"] < hyd["volumetric_strain_at_max"], "permanent strain below the maximum")
check(hyd["deviatoric_stress_at_max_pa"] < 0.05 * hyd["max_mean_stress_pa"], "hydrostatic: the stress stays isotropic")
for f in failures: print("FAIL:", f)
print(f"{1 if not failures else 0} passed, {1 if failures else 0} failed")
sys.exit(1 if failures else 0)
PY
