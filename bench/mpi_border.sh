#!/usr/bin/env bash
# What the ranks exchange each step against the size of their shares: the bonded
# block on P ranks of 1 thread (P from RANKS, oversubscribed: the figures are
# counts, not times), its DEs put in Morton order as the slab's are (so that
# shares are compact pieces of the block, not slabs of its lattice), with, per rank, its DEs, the DE and interaction records it
# sends a step (72 B and 88 B each), the bytes, and the messages; at a build
# (the mean over the run's builds) the DE records it sends (80 B each: the ghost
# layer, then what the new shares lack) and the cells every rank lists (8 B
# each, received by every rank); and whether final.csv is identical to one rank's.
# usage: bench/mpi_border.sh [N=320000] [STEPS=20] [RANKS="2 4 8 16"]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-320000}
steps=${2:-20}
rank_counts=${3:-2 4 8 16}
demcrete=${DEMCRETE:-$root/build/app/demcrete}
make_block=${MAKE_BLOCK:-$root/../shared/bench/make_block.py}
python=${PYTHON:-/usr/bin/python3}
source "$root/bench/mpi_oversubscribed.sh"
source "$root/bench/block_scenario.sh"
echo "date: $(date -I)  machine: $(nproc) cores  DEs: $n  steps: $steps  binary: $demcrete"
write_block_scenario "$python" "$make_block" "$n" "$work" "$steps" "$steps"
"$python" - "$work/block.csv" <<'PY'
import sys
path = sys.argv[1]
lines = open(path).read().splitlines()
rows = [l.split(",") for l in lines[1:]]
cell = min(float(r[3]) for r in rows)
lo = [min(float(r[a]) for r in rows) for a in range(3)]
def key(r):  # the Z-curve of cells R_min wide, as build/spatial_order.cpp
    c = [int((float(r[a]) - lo[a]) / cell) for a in range(3)]
    return sum(((c[a] >> b) & 1) << (3 * b + a) for a in range(3) for b in range(21))
rows.sort(key=key)
open(path, "w").write("\n".join([lines[0]] + [",".join(r) for r in rows]) + "\n")
PY
"$demcrete" run "$work/block.toml" --out "$work/ranks-1" --threads 1 --quiet > /dev/null
for p in $rank_counts; do
  mpirun -np "$p" "$demcrete" run "$work/block.toml" --out "$work/ranks-$p" --threads 1 --quiet > /dev/null
done
"$python" - "$work" $rank_counts <<'PY'
import filecmp, json, sys
w, counts = sys.argv[1], [int(p) for p in sys.argv[2:]]
print("ranks  DEs/rank  DE records/rank  interaction records/rank  kB/rank a step  messages/rank  "
      "build: DE records/rank  kB/rank  cells  kB every rank receives  same bits")
for p in counts:
    s = json.load(open(f"{w}/ranks-{p}/summary.json"))
    m = s["n_particles"] / p
    des, inter, msgs = s["border_des"] / p, s["border_interactions"] / p, s["border_messages"] / p
    build_des, cells = s["build_de_records"] / p, s["build_cells"]
    same = filecmp.cmp(f"{w}/ranks-1/final.csv", f"{w}/ranks-{p}/final.csv", shallow=False)
    print(f"{p:5d}  {m:8.0f}  {des:15.0f}  {inter:24.0f}  {(72 * des + 88 * inter) / 1e3:14.1f}  {msgs:13.2f}  "
          f"{build_des:22.0f}  {80 * build_des / 1e3:7.1f}  {cells:5.0f}  {8 * cells / 1e3:22.1f}  "
          f"{'yes' if same else 'NO'}")
PY
