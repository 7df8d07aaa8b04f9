#!/usr/bin/python3
"""Calibrates the open local parameters (SPEC 5 targets) by running the
uniaxial, tension and hydrostatic tests of the slab's own concrete
(examples/uniaxial-slab.toml, tension.toml, hydrostatic-slab.toml) with demcrete and
adjusting one parameter per target:

  Young's modulus E (30-35 GPa)     <- concrete.interaction_range (lambda: links per DE)
  tensile strength f_t (3.2-4.8 MPa) <- concrete.sigma_c1_pa (sigma_c1: the links' tensile limit)
  strength f_c (40 MPa)             <- concrete.cohesion_pa (C: the links fail in shear)
  eps_v at 650 MPa (8-10 %)         <- concrete.eps_c2
  Poisson's ratio (0.15-0.25)       is checked, not steered (K_s/K_n sets it, and stays)

The default slopes are those measured on the slab's concrete (docs/calibration.md).

Each update is a secant step in log-log space on the latest two runs (a default
slope before that), parameters kept in their ranges. Writes, into --out:
calibrated.toml (the parameter set), report.md (every iteration and the final
figures), and the run folders (plots in each).

usage: tools/calibrate.py [--out DIR] [--iterations N] [--threads N] [--set KEY=VALUE]...
"""
import argparse, json, math, os, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEMCRETE = os.environ.get("DEMCRETE", os.path.join(ROOT, "build", "app", "demcrete"))

# parameter, its range, the target quantity, the target value, default log slope d ln(q)/d ln(p)
KNOBS = [
    ("concrete.interaction_range", (1.0, 2.5), "young_modulus_pa", 32.5e9, 1.6),
    ("concrete.sigma_c1_pa", (5e6, 200e6), "tensile_strength_pa", 4.0e6, 0.82),
    ("concrete.cohesion_pa", (0.5e6, 50e6), "peak_stress_pa", 40e6, 0.50),
    ("concrete.eps_c2", (0.002, 0.2), "volumetric_strain_650", 0.09, 0.4),
]
EXAMPLES = {"uniaxial": "uniaxial-slab", "tension": "tension", "hydrostatic": "hydrostatic-slab"}


def defaults(keys):
    """The defaults of the given scenario keys, as `demcrete run --keys` lists them
    (name, type, default, range: one key a line)."""
    listing = subprocess.run([DEMCRETE, "run", "--keys"], check=True, capture_output=True, text=True).stdout
    found = {}
    for line in listing.splitlines():
        fields = line.split()
        if len(fields) >= 3 and fields[0] in keys:
            found[fields[0]] = float(fields[2])
    missing = set(keys) - set(found)
    if missing:
        sys.exit(f"error: {DEMCRETE}:0: `run --keys` lists no default for {sorted(missing)}")
    return found


def run(kind, out, sets, threads):
    example = os.path.join(ROOT, "examples", f"{EXAMPLES[kind]}.toml")
    args = [DEMCRETE, "run", example, "--out", out, "--quiet", "--threads", str(threads), "--set", "simulation.vtk_every=-1"]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    subprocess.run(args, check=True)
    s = json.load(open(os.path.join(out, "summary.json")))
    if kind == "hydrostatic":
        # eps_v where the loading curve crosses 650 MPa (or the last point when it does not reach it)
        import csv
        rows = list(csv.DictReader(open(os.path.join(out, "series.csv"))))
        ev = None
        for a, b in zip(rows, rows[1:]):
            pa, pb = float(a["mean_stress_pa"]), float(b["mean_stress_pa"])
            if pa < 650e6 <= pb:
                ea, eb = float(a["volumetric_strain"]), float(b["volumetric_strain"])
                ev = ea + (650e6 - pa) / (pb - pa) * (eb - ea)
                break
        if ev is None:  # extrapolate with the final tangent
            ev = s["volumetric_strain_at_max"] * 650e6 / max(s["max_mean_stress_pa"], 1.0)
        s["volumetric_strain_650"] = ev
    return s


def miss(m):
    """Sum of the relative misses of the targets (0 when all are met)."""
    def outside(value, lo, hi):
        return max(0.0, lo - value, value - hi) / (0.5 * (lo + hi))
    return (outside(m["young_modulus_pa"], 30e9, 35e9) + outside(m["peak_stress_pa"], 38e6, 42e6) +
            outside(m["poisson_ratio"], 0.15, 0.25) + outside(m["volumetric_strain_650"], 0.08, 0.10) +
            outside(m["tensile_strength_pa"], 3.2e6, 4.8e6))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join("out", "calibration"))
    ap.add_argument("--iterations", type=int, default=6)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()
    if os.path.exists(a.out) and os.listdir(a.out):
        print(f"error: {a.out}:0: output folder exists and is not empty; give a new --out", file=sys.stderr)
        sys.exit(2)
    os.makedirs(a.out, exist_ok=True)
    # Start from the program's own defaults (docs/calibration.md).
    params = defaults([k for k, *_ in KNOBS])
    fixed = {}  # other --set keys (specimen size, radii, ...), passed to every run unchanged
    for kv in a.set:
        k, v = kv.split("=", 1)
        if k in params:
            params[k] = float(v)
        else:
            fixed[k] = v
    history = []
    lines = ["# Calibration runs", "", "| it | " + " | ".join(k for k, *_ in KNOBS) +
             " | E (GPa) | f_c (MPa) | nu | f_t (MPa) | eps_v at 650 MPa (%) |", "|" + "---|" * (len(KNOBS) + 6)]
    for it in range(a.iterations):
        uni = run("uniaxial", os.path.join(a.out, f"uniaxial-{it}"), {**fixed, **params}, a.threads)
        ten = run("tension", os.path.join(a.out, f"tension-{it}"), {**fixed, **params}, a.threads)
        hyd = run("hydrostatic", os.path.join(a.out, f"hydrostatic-{it}"), {**fixed, **params}, a.threads)
        measured = dict(uni)
        measured["tensile_strength_pa"] = ten["tensile_strength_pa"]
        measured["volumetric_strain_650"] = hyd["volumetric_strain_650"]
        history.append((dict(params), measured))
        lines.append(f"| {it} | " + " | ".join(f"{params[k]:.4g}" for k, *_ in KNOBS) +
                     f" | {uni['young_modulus_pa']/1e9:.1f} | {uni['peak_stress_pa']/1e6:.1f} | {uni['poisson_ratio']:.3f} |"
                     f" {ten['tensile_strength_pa']/1e6:.2f} |"
                     f" {100*hyd['volumetric_strain_650']:.2f} |")
        print(lines[-1], flush=True)
        done = (30e9 <= uni["young_modulus_pa"] <= 35e9 and abs(uni["peak_stress_pa"] / 40e6 - 1) <= 0.05 and
                0.15 <= uni["poisson_ratio"] <= 0.25 and 0.08 <= hyd["volumetric_strain_650"] <= 0.10 and
                3.2e6 <= ten["tensile_strength_pa"] <= 4.8e6)
        if done:
            break
        new = dict(params)
        for key, (lo, hi), quantity, target, slope in KNOBS:
            q = measured[quantity]
            if q <= 0:
                continue
            if len(history) >= 2:  # secant slope from the last two runs, when the parameter moved
                (p0, m0), (p1, m1) = history[-2], history[-1]
                if p0[key] != p1[key] and m0[quantity] > 0 and m1[quantity] > 0 and m0[quantity] != m1[quantity]:
                    s = math.log(m1[quantity] / m0[quantity]) / math.log(p1[key] / p0[key])
                    if abs(s) > 0.02 and (s > 0) == (slope > 0):
                        slope = s
            value = params[key] * math.exp(math.log(target / q) / slope)
            value = params[key] * min(max(value / params[key], 0.8), 1.25)  # small steps: the knobs interact
            new[key] = min(max(value, lo), hi)
        params = new
    with open(os.path.join(a.out, "calibrated.toml"), "w") as f:
        f.write("# calibrated by tools/calibrate.py\n[concrete]\n")
        best_params, best = min(history, key=lambda h: miss(h[1]))
        for k, v in best_params.items():
            f.write(f"{k.split('.', 1)[1]} = {v:.6g}\n")
    lines += ["", "Best: E = %.1f GPa, f_c = %.1f MPa, nu = %.3f, f_t = %.2f MPa, eps_v(650 MPa) = %.2f %%" %
              (best["young_modulus_pa"] / 1e9, best["peak_stress_pa"] / 1e6, best["poisson_ratio"],
               best["tensile_strength_pa"] / 1e6, 100 * best["volumetric_strain_650"])]
    open(os.path.join(a.out, "report.md"), "w").write("\n".join(lines) + "\n")
    print(lines[-1])


if __name__ == "__main__":
    main()
