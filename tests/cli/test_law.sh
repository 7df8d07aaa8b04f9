# The single-link driver (SPEC 7) reproduces the SPEC 3.1 formulas worked out by hand.
source "$(dirname "$0")/common.sh"
printf 'u_m,s_m,theta_rad\n-1e-6,0,0\n-5e-5,0,0\n-4e-5,0,0\n-3.3e-5,0,0\n-2e-5,0,0\n0,0,0\n' > "$WORK/history.csv"
"$DEMCRETE" law --history "$WORK/history.csv" --set concrete.sigma_c1_pa=30e6 --set concrete.unload_ratio=2 \
  --set link.r1_m=0.01 --set link.r2_m=0.01 > "$WORK/out.csv"
python3 - "$WORK/out.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
E, r, sigma_c1, zeta1, kappa_u = 30e9, 0.01, 30e6, 10.0, 2.0
kn = E * r                                   # K_n = E R_avg
s_int = math.pi * (r * r + r * r) / 2        # S_int
f_c1 = sigma_c1 * s_int
delta1 = f_c1 / kn
hand = []
hand.append((-kn * 1e-6, "elastic"))                                  # AB
f_max = f_c1 + kn / zeta1 * (5e-5 - delta1)                           # BC at delta = 5e-5
hand.append((-f_max, "hardening1"))
k_u = max(kappa_u * kn, f_max / 5e-5)
delta_p = 5e-5 - f_max / k_u
f_tmax = 0.1 * f_c1                                                   # gamma_t F_c1
w_t = f_tmax / kn
w_r = w_t * (1 + 5.0)                                                 # zeta = 5
hand.append((k_u * (-4e-5 + delta_p), "unloading"))                   # back down the K_u line
w = -3.3e-5 + delta_p                                                 # tension from the shifted origin
assert 0 < w < w_t
hand.append((kn * w, "unloading"))
w = -2e-5 + delta_p
assert w_t < w < w_r
hand.append((f_tmax - kn / 5.0 * (w - w_t), "softening"))
assert 0 + delta_p > w_r                                              # back at u = 0: past rupture
hand.append((0.0, "broken"))
assert len(rows) == len(hand), rows
for row, (force, state) in zip(rows, hand):
    got = float(row["F_n"])
    assert abs(got - force) <= 1e-9 * max(abs(force), 1.0), (row, force)
    assert row["state"] == state, (row, state)
print("1 passed, 0 failed")
PY
