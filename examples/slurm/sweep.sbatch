#!/usr/bin/env bash
# One task of a demcrete sweep on a Slurm cluster, submitted by submit-sweep.sh:
#   sweep.sbatch point   DEMCRETE OUT SCENARIO.toml --vary ... [--set ...]   (a job array's task: point $SLURM_ARRAY_TASK_ID)
#   sweep.sbatch collect DEMCRETE OUT SCENARIO.toml --vary ... [--set ...]   (after the array: sweep.csv and the plots)
# A point uses every core Slurm gives the task (--cpus-per-task); its results do
# not depend on the count. Edit the #SBATCH lines for your cluster.
#SBATCH --job-name=demcrete-sweep
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=16
#SBATCH --time=01:00:00
set -euo pipefail
mode=$1 demcrete=$2 out=$3
shift 3
threads=${SLURM_CPUS_PER_TASK:-0}  # 0: every core the task may use
case "$mode" in
  point) exec "$demcrete" sweep "$@" --out "$out" --point "${SLURM_ARRAY_TASK_ID:?not a job array task}" --threads "$threads" --quiet ;;
  collect) exec "$demcrete" sweep "$@" --out "$out" --collect ;;
  *) echo "error: sweep.sbatch: the mode is point or collect, not '$mode'" >&2; exit 2 ;;
esac
