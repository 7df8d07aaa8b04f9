#!/usr/bin/env bash
# The reference impact's first milliseconds run by two builds, alternated: each
# run's particle-steps/s (summary.json), the median ratio new / old, and whether
# both wrote the same final.csv. Each build runs its own embedded default
# (`demcrete run` with no scenario) unless a SCENARIO is given; extra --set options
# after the arguments go to both, NEW_ARGS (words) to the new build alone: its
# keys for the old build's model, say. The packings are cached: the first run of each
# build packs its slab (not timed: the rate is the stepping loop's).
# usage: bench/impact_versus.sh OLD_DEMCRETE [NEW=build/app/demcrete] [THREADS=2]
#        [REPEATS=3] [DURATION_S=0.002] [SCENARIO|-] [--set KEY=VALUE]...
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[ $# -ge 1 ] || { echo "usage: bench/impact_versus.sh OLD_DEMCRETE [NEW] [THREADS] [REPEATS] [DURATION_S] [SCENARIO|-] [--set ...]" >&2; exit 2; }
old=$1
new=${2:-$root/build/app/demcrete}
threads=${3:-2}
repeats=${4:-3}
duration=${5:-0.002}
scenario=${6:--}
shift $(( $# > 6 ? 6 : $# ))
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=()
[ "$scenario" = "-" ] || args=("$scenario")
read -r -a new_args <<< "${NEW_ARGS:-}"
echo "machine: $(nproc) cores  threads: $threads  repeats: $repeats  first $duration s  old: $old  new: $new"
run() {  # old|new OUT DURATION_S EXTRA...
  local b=$1 out=$2 d=$3 bin=$old
  shift 3
  local own=()
  [ "$b" = new ] && bin=$new && own=("${new_args[@]}")
  "$bin" run "${args[@]}" --out "$out" --threads "$threads" --quiet \
    --set simulation.duration_s="$d" --set simulation.vtk_every=-1 "$@" "${own[@]}" >/dev/null
}
echo "new build's own arguments: ${NEW_ARGS:-none}"
for b in old new; do run $b "$work/warm-$b" 1e-6 "$@"; done  # packs (or reads the cache), untimed
for r in $(seq 1 "$repeats"); do
  for b in old new; do run $b "$work/$b-$r" "$duration" "$@"; done
done
python3 - "$work" "$repeats" <<'PY'
import json, statistics, sys, filecmp, os
work, repeats = sys.argv[1], int(sys.argv[2])
ratios = []
for r in range(1, repeats + 1):
    o = json.load(open(f"{work}/old-{r}/summary.json"))
    n = json.load(open(f"{work}/new-{r}/summary.json"))
    ratio = n["particle_steps_per_s"] / o["particle_steps_per_s"]
    ratios.append(ratio)
    print(f"run {r}: old {o['particle_steps_per_s']:.3e} particle-steps/s ({o['steps']} steps, {o['n_particles']} DEs), "
          f"new {n['particle_steps_per_s']:.3e} ({n['steps']} steps, {n['n_particles']} DEs): new / old {ratio:.3f}")
print(f"median new / old: {statistics.median(ratios):.3f}")
same = all(filecmp.cmp(f"{work}/{b}-1/final.csv", f"{work}/{b}-{r}/final.csv", shallow=False)
           for b in ("old", "new") for r in range(1, repeats + 1))
print(f"each build's final.csv the same in every run: {'yes' if same else 'NO'}")
print(f"old and new final.csv identical: {'yes' if filecmp.cmp(f'{work}/old-1/final.csv', f'{work}/new-1/final.csv', shallow=False) else 'no'}")
PY
