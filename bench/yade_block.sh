#!/usr/bin/env bash
# The peer benchmark of ../shared/bench: the bonded FCC block, demcrete and YADE
# CPM on the same file, same run, same thread count; prints both particle-steps/s
# and their ratio. usage: bench/yade_block.sh [N_DES=20000] [STEPS=300] [THREADS="1 2"] [REPEATS=1]
# With REPEATS > 1 the two codes run alternately that many times per thread
# count, and the median of the ratios is printed too: this machine's speed moves
# by +-15 % from one run to the next, for both codes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-20000}
steps=${2:-300}
threads=${3:-"1 2"}
repeats=${4:-1}
shared=${SHARED_BENCH:-$root/../shared/bench}
demcrete=${DEMCRETE:-$root/build/app/demcrete}
command -v yade > /dev/null || { echo "yade is not installed: apt-get install -y yade" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$root/bench/block_scenario.sh"
# Series rows (link statistics, a serial pass) every 100 steps, not every step.
write_block_scenario python3 "$shared/make_block.py" "$n" "$work" "$steps" 100
echo "date: $(date -I)  machine: $(nproc) cores  block: $n target DEs, $steps steps"
for t in $threads; do
  : > "$work/ratios$t"
  for r in $(seq "$repeats"); do
  rm -rf "$work/d$t"
  "$demcrete" run "$work/block.toml" --out "$work/d$t" --threads "$t" --quiet
  (cd "$work" && yade -n -x -j"$t" "$shared/yade_cpm_block.py" block.csv "$steps" 2> /dev/null | grep '^{' > "yade$t.json")
  python3 - "$work/d$t/summary.json" "$work/yade$t.json" "$t" "$work/ratios$t" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); y = json.load(open(sys.argv[2]))
ratio = d['particle_steps_per_s'] / y['particle_steps_per_s']
print(f"threads {sys.argv[3]}: demcrete {d['particle_steps_per_s']:.3e} particle-steps/s ({d['n_particles']} DEs, "
      f"{d['n_links_initial']} links), YADE CPM {y['particle_steps_per_s']:.3e} ({y['n_particles']} DEs, {y['links']} links), "
      f"ratio {ratio:.2f}")
open(sys.argv[4], 'a').write(f"{ratio}\n")
PY
  done
  if [ "$repeats" -gt 1 ]; then
    python3 -c "import statistics, sys; r = [float(x) for x in open(sys.argv[1])]; print(f'threads {sys.argv[2]}: median ratio {statistics.median(r):.2f} over {len(r)} alternated runs (min {min(r):.2f}, max {max(r):.2f})')" "$work/ratios$t" "$t"
  fi
done
