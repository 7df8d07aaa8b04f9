#!/usr/bin/env bash
# The bonded block on 2 MPI ranks of 1 thread against 1 rank of 2 threads, alternated:
# particle-steps/s of each (the step loop's rate, summary.json), the median ratio,
# what the ranks share per step (the DEs and interactions at the borders of their
# shares), and whether final.csv is identical.
# usage: bench/mpi_block.sh [N=320000] [STEPS=200] [REPEATS=3]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-320000}
steps=${2:-200}
repeats=${3:-3}
demcrete=${DEMCRETE:-$root/build/app/demcrete}
make_block=${MAKE_BLOCK:-$root/../shared/bench/make_block.py}
python=${PYTHON:-/usr/bin/python3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$root/bench/block_scenario.sh"
echo "date: $(date -I)  machine: $(nproc) cores  DEs: $n  steps: $steps  binary: $demcrete"
write_block_scenario "$python" "$make_block" "$n" "$work" "$steps" "$steps"
for r in $(seq "$repeats"); do
  "$demcrete" run "$work/block.toml" --out "$work/threads-$r" --threads 2 --quiet > /dev/null
  mpirun -np 2 "$demcrete" run "$work/block.toml" --out "$work/ranks-$r" --threads 1 --quiet > /dev/null
done
"$python" - "$work" "$repeats" <<'PY'
import filecmp, json, statistics, sys
w, repeats = sys.argv[1], int(sys.argv[2])
rate = lambda d: json.load(open(f"{w}/{d}/summary.json"))["particle_steps_per_s"]
s = json.load(open(f"{w}/threads-1/summary.json"))
n, links = s["n_particles"], s["n_links_initial"]
threads = [rate(f"threads-{r}") for r in range(1, repeats + 1)]
ranks = [rate(f"ranks-{r}") for r in range(1, repeats + 1)]
ratios = [b / a for a, b in zip(threads, ranks)]
same = all(filecmp.cmp(f"{w}/threads-1/final.csv", f"{w}/ranks-{r}/final.csv", shallow=False) for r in range(1, repeats + 1))
# Each step each rank sends the other the DEs of its own that the other reads
# (positions, velocities, spins: 72 B each), rank 0 sends rank 1 the interactions
# whose `second` rank 1 steps (88 B each), and both share their block sums;
# summary.json counts the records of both ranks.
r = json.load(open(f"{w}/ranks-1/summary.json"))
des, inter = r["border_des"], r["border_interactions"]
print(f"2 ranks x 1 thread: " + ", ".join(f"{x:.3e}" for x in ranks) + " particle-steps/s")
print(f"1 rank x 2 threads: " + ", ".join(f"{x:.3e}" for x in threads))
print(f"ratio 2 ranks / 2 threads: " + ", ".join(f"{x:.3f}" for x in ratios) + f"; median {statistics.median(ratios):.3f}")
print(f"{n} DEs, {links} links; at the borders {des} DEs and {inter} interactions: "
      f"{(72 * des + 88 * inter) / 1e6:.2f} MB shared a step (against {120 * n / 1e6:.1f} MB of all DEs' "
      f"kinematics and forces); final.csv identical: {'yes' if same else 'NO'}")
PY
