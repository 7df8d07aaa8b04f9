#!/usr/bin/env bash
# One demcrete run on several nodes of a Slurm cluster, its DEs shared out among
# MPI ranks (docs/parallel.md): the same bits as on one rank.
#   sbatch examples/slurm/run-mpi.sbatch DEMCRETE SCENARIO.toml OUT [--set KEY=VALUE]...
# Each rank takes the cores Slurm gives its task (--cpus-per-task). At the time
# limit Slurm sends SIGTERM to every task: the ranks agree on it after the step,
# rank 0 writes a checkpoint, and `demcrete run --restart OUT` (on any number of
# ranks) continues. Edit the #SBATCH lines for your cluster.
#SBATCH --job-name=demcrete-run
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=2
#SBATCH --cpus-per-task=8
#SBATCH --time=02:00:00
set -euo pipefail
demcrete=$1 scenario=$2 out=$3
shift 3
exec srun --cpu-bind=cores "$demcrete" run "$scenario" --out "$out" --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
