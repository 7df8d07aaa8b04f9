#!/usr/bin/env bash
# Particle-steps/s of the generic scenario on the benchmark block of
# ../shared/bench (FCC, bottom clamped, top moving down), with 1 and 2 threads.
# usage: bench/free_block.sh [N_DES=20000] [STEPS=300] [cohesive=false]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-20000}
steps=${2:-300}
cohesive=${3:-false}
demcrete=${DEMCRETE:-$root/build/app/demcrete}
make_block=${MAKE_BLOCK:-$root/../shared/bench/make_block.py}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$make_block" "$n" "$work/block.csv" > /dev/null
cat > "$work/block.toml" <<TOML
[simulation]
type = "free"
steps = $steps
cohesive = $cohesive
vtk_every = -1
[particles]
file = "block.csv"
[concrete]
interaction_range = 1.5
TOML
declare -A rate
for t in 1 2; do
  "$demcrete" run "$work/block.toml" --out "$work/t$t" --threads "$t" --quiet
  rate[$t]=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['particle_steps_per_s'])" "$work/t$t/summary.json")
done
cmp -s "$work/t1/final.csv" "$work/t2/final.csv" && same=yes || same=NO
python3 - "$work/t1/summary.json" "${rate[1]}" "${rate[2]}" "$same" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r1, r2 = float(sys.argv[2]), float(sys.argv[3])
print(f"date: {__import__('datetime').date.today()}  DEs: {s['n_particles']}  links: {s['n_links_initial']}  steps: {s['steps']}")
print(f"1 thread : {r1:.3e} particle-steps/s")
print(f"2 threads: {r2:.3e} particle-steps/s  (parallel efficiency {r2 / (2 * r1) * 100:.0f} %)")
print(f"final.csv identical with 1 and 2 threads: {sys.argv[4]}")
PY
