#!/usr/bin/env bash
# What each MPI rank holds in memory: the bonded block on 1, 2 and 3 ranks of 1
# thread, each rank's resident memory (VmRSS) sampled every half second: its peak
# (its high-water mark, VmHWM) and its median over the
# second half of the run (the steps, when each rank holds its own interactions
# and ghosts; docs/parallel.md).
# RESTART=1: each run then continued from its last checkpoint on as many ranks,
# measured alike.
# usage: [RESTART=1] bench/mpi_memory.sh [N=320000] [STEPS=300] [RANKS="1 2 3"]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-320000}
steps=${2:-300}
rank_counts=${3:-"1 2 3"}
demcrete=${DEMCRETE:-$root/build/app/demcrete}
make_block=${MAKE_BLOCK:-$root/../shared/bench/make_block.py}
python=${PYTHON:-/usr/bin/python3}
source "$root/bench/mpi_oversubscribed.sh"
source "$root/bench/block_scenario.sh"
echo "date: $(date -I)  machine: $(nproc) cores  DEs: $n  steps: $steps  binary: $demcrete"
write_block_scenario "$python" "$make_block" "$n" "$work" "$steps" "$steps"
# Samples the ranks of `mpirun -np RANKS ARGS...` until they end, then prints
# each rank's figures under LABEL.
measure() {  # label ranks args...
  local label=$1 ranks=$2
  shift 2
  : > "$work/samples"
  mpirun -np "$ranks" "$demcrete" "$@" --threads 1 --quiet > /dev/null &
  launcher=$!
  while kill -0 "$launcher" 2> /dev/null; do
    for p in $(pgrep -P "$launcher" || true); do
      # (VmHWM, the high-water mark, catches a peak between two samples.)
      mem=$(awk '/^VmRSS/ {rss = $2} /^VmHWM/ {hwm = $2} END {if (rss) print rss, hwm}' "/proc/$p/status" 2> /dev/null || true)
      rank=$(tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | sed -n 's/^OMPI_COMM_WORLD_RANK=//p' || true)
      [ -n "$mem" ] && [ -n "$rank" ] && echo "$rank $mem" >> "$work/samples"
    done
    sleep 0.5
  done
  wait "$launcher"
  "$python" - "$work/samples" "$ranks" "$n" "$label" <<'PY'
import collections, statistics, sys
samples, peak = collections.defaultdict(list), collections.defaultdict(float)
for line in open(sys.argv[1]):
    rank, kb, hwm = line.split()
    samples[int(rank)].append(int(kb) / 1024)
    peak[int(rank)] = max(peak[int(rank)], int(hwm) / 1024)
ranks, n, label = int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
for r in sorted(samples):
    v = samples[r]
    steps = v[len(v) // 2:]
    print(f"{label}: {ranks} ranks, rank {r}: peak {peak[r]:.0f} MiB, during the steps {statistics.median(steps):.0f} MiB "
          f"({statistics.median(steps) * 2**20 / n:.0f} B a DE; {len(v)} samples)")
PY
}
for ranks in $rank_counts; do
  if [ "${RESTART:-0}" = 1 ]; then
    # A checkpoint at a third and at two thirds of the steps, then the run
    # continued from the last one on as many ranks.
    measure run "$ranks" run "$work/block.toml" --out "$work/out-$ranks" \
      --set simulation.checkpoint_every_steps=$(( steps / 3 ))
    measure restart "$ranks" run --restart "$work/out-$ranks"
  else
    measure run "$ranks" run "$work/block.toml" --out "$work/out-$ranks"
  fi
done
