#!/usr/bin/env bash
# A demcrete sweep as a Slurm job array: one array task per point, each on one
# node, then one job that writes sweep.csv and the plots when every task has ended.
# Run it where sbatch is, with the sweep's own arguments:
#   examples/slurm/submit-sweep.sh OUT SCENARIO.toml --vary KEY=V1,V2,... [--vary ...] [--set KEY=VALUE]...
# Every point is checked first (bad input: one line, exit 2, nothing submitted).
# A task that is stopped (time limit: Slurm's SIGTERM) checkpoints; submitting the
# same sweep again continues it, and runs no finished point again. demcrete is
# taken from $DEMCRETE, or from PATH.
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 OUT SCENARIO.toml --vary KEY=V1,V2,... [--vary ...] [--set KEY=VALUE]..." >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
out=$1
shift
demcrete=$(command -v "${DEMCRETE:-demcrete}") || { echo "error: demcrete not found (set DEMCRETE or PATH)" >&2; exit 2; }
points=$("$demcrete" sweep "$@" --out "$out" --prepare | wc -l)
array=$(sbatch --parsable --array=1-"$points" --output="$out/logs/slurm-%A_%a.out" \
  "$here/sweep.sbatch" point "$demcrete" "$out" "$@")
collect=$(sbatch --parsable --dependency=afterany:"$array" --ntasks=1 --cpus-per-task=1 --time=00:10:00 \
  --output="$out/logs/slurm-collect-%j.out" "$here/sweep.sbatch" collect "$demcrete" "$out" "$@")
echo "submitted: $points points as job array $array, then the collection as job $collect; results in $out/sweep.csv"
