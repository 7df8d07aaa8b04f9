#!/usr/bin/env bash
# The packing of a scenario's specimen from an empty cache (the reference slab
# around its bars by default), by two builds of demcrete alternated REPEATS
# times in one run: each run's packing time (the "built in" figure the program
# prints), the median ratio OLD / NEW, and whether both wrote the same packing.
# usage: bench/packing.sh OLD_DEMCRETE [NEW_DEMCRETE=build/app/demcrete] [THREADS=2] [REPEATS=3] [SCENARIO]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
old=${1:?usage: bench/packing.sh OLD_DEMCRETE [NEW_DEMCRETE] [THREADS] [REPEATS] [SCENARIO]}
new=${2:-$root/build/app/demcrete}
threads=${3:-2}
repeats=${4:-3}
scenario=${5:-$root/examples/impact-reference.toml}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "date: $(date -I)  machine: $(nproc) cores  scenario: $scenario  threads: $threads"
pack() {  # BINARY TAG: one step of the scenario, its packing made in an empty cache
  rm -rf "$work/cache" "$work/out"
  DEMCRETE_CACHE="$work/cache" "$1" run "$scenario" --out "$work/out" --threads "$threads" \
    --set simulation.steps=1 --set simulation.vtk_every=-1 >"$work/log" 2>&1
  seconds=$(sed -n 's/.*built in \([0-9.]*\) s.*/\1/p' "$work/log" | head -1)
  [ -n "$seconds" ] || { cat "$work/log" >&2; echo "error: bench/packing.sh: no packing time from $1" >&2; exit 1; }
  cp "$work"/cache/*.csv "$work/$2.csv"
  echo "$seconds"
}
ratios=()
for k in $(seq 1 "$repeats"); do
  t_old=$(pack "$old" old)
  t_new=$(pack "$new" new)
  same=$(cmp -s "$work/old.csv" "$work/new.csv" && echo "the same packing" || echo "DIFFERENT packings")
  echo "run $k: old $t_old s  new $t_new s  ratio $(python3 -c "print(f'{$t_old / $t_new:.3f}')")  ($same)"
  ratios+=("$(python3 -c "print($t_old / $t_new)")")
done
python3 -c "import statistics, sys; print(f'median ratio old / new: {statistics.median(map(float, sys.argv[1:])):.3f}')" "${ratios[@]}"
