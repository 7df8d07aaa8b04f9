#!/usr/bin/env bash
# What a build of the neighbour list exchanges on P MPI ranks of 1 thread
# (oversubscribed: counts, not times), on the reference impact's first
# DURATION_S (its builds come every few tens of steps, where the bonded block
# has none): per rank its DEs, the DE records it sends at a build (80 B each:
# the ghost layer, the DEs near its share, then those the new shares lack),
# against the (P - 1)/P of every DE (72 B each) that every rank received when
# each held every DE's kinematics for its search; the cells every rank lists
# (8 B each, received by every rank); the DE records it sends a step, for
# comparison; and whether final.csv is identical to one rank's.
# usage: bench/mpi_build.sh [DURATION_S=3e-4] [RANKS="2 4 8 16"]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
duration=${1:-3e-4}
rank_counts=${2:-2 4 8 16}
demcrete=${DEMCRETE:-$root/build/app/demcrete}
python=${PYTHON:-/usr/bin/python3}
source "$root/bench/mpi_oversubscribed.sh"
echo "date: $(date -I)  machine: $(nproc) cores  the reference impact's first $duration s  binary: $demcrete"
args=(--threads 1 --quiet --set "simulation.duration_s=$duration" --set simulation.vtk_every=-1)
"$demcrete" run "${args[@]}" --out "$work/ranks-1" > /dev/null
for p in $rank_counts; do
  mpirun -np "$p" "$demcrete" run "${args[@]}" --out "$work/ranks-$p" > /dev/null
done
"$python" - "$work" $rank_counts <<'PY'
import filecmp, json, sys
w, counts = sys.argv[1], [int(p) for p in sys.argv[2:]]
print("ranks  DEs/rank  builds  build: DE records/rank  kB/rank  whole kinematics: kB/rank  cells  kB every rank receives"
      "  a step: DE records/rank  same bits")
for p in counts:
    s = json.load(open(f"{w}/ranks-{p}/summary.json"))
    n = s["n_particles"]
    build_des, cells = s["build_de_records"] / p, s["build_cells"]
    whole = 72 * n * (p - 1) / p
    same = filecmp.cmp(f"{w}/ranks-1/final.csv", f"{w}/ranks-{p}/final.csv", shallow=False)
    print(f"{p:5d}  {n / p:8.0f}  {s['neighbour_rebuilds']:6d}  {build_des:22.0f}  {80 * build_des / 1e3:7.1f}  "
          f"{whole / 1e3:25.1f}  {cells:5.0f}  {8 * cells / 1e3:22.1f}  {s['border_des'] / p:23.0f}  "
          f"{'yes' if same else 'NO'}")
PY
