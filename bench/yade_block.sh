#!/usr/bin/env bash
# The peer benchmark of ../shared/bench: the bonded FCC block, demcrete and YADE
# CPM on the same file, same run, same thread count; prints both particle-steps/s
# and their ratio. usage: bench/yade_block.sh [N_DES=20000] [STEPS=300] [THREADS="1 2"]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-20000}
steps=${2:-300}
threads=${3:-"1 2"}
shared=${SHARED_BENCH:-$root/../shared/bench}
demcrete=${DEMCRETE:-$root/build/app/demcrete}
command -v yade > /dev/null || { echo "yade is not installed: apt-get install -y yade" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$shared/make_block.py" "$n" "$work/block.csv" > /dev/null
cat > "$work/block.toml" <<TOML
[simulation]
type = "free"
steps = $steps
cohesive = true
damping = 0.1
vtk_every = -1
series_every = 100       # series rows (link statistics, a serial pass) every 100 steps, not every step
[particles]
file = "block.csv"
[concrete]
interaction_range = 1.5
TOML
echo "date: $(date -I)  machine: $(nproc) cores  block: $n target DEs, $steps steps"
for t in $threads; do
  "$demcrete" run "$work/block.toml" --out "$work/d$t" --threads "$t" --quiet
  (cd "$work" && yade -n -x -j"$t" "$shared/yade_cpm_block.py" block.csv "$steps" 2> /dev/null | grep '^{' > "yade$t.json")
  python3 - "$work/d$t/summary.json" "$work/yade$t.json" "$t" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); y = json.load(open(sys.argv[2]))
print(f"threads {sys.argv[3]}: demcrete {d['particle_steps_per_s']:.3e} particle-steps/s ({d['n_particles']} DEs, "
      f"{d['n_links_initial']} links), YADE CPM {y['particle_steps_per_s']:.3e} ({y['n_particles']} DEs, {y['links']} links), "
      f"ratio {d['particle_steps_per_s'] / y['particle_steps_per_s']:.2f}")
PY
done
