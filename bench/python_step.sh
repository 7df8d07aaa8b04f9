#!/usr/bin/env bash
# The Python module's overhead: the same scenario stepped by `demcrete run` and by
# demcrete.Simulation.step from Python, alternated REPEATS times in one run, with the
# same thread count; prints each run's particle-steps/s (the steps of the loop over its
# wall time, as summary.json reports it) and the median ratio Python / CLI.
# Default: the first millisecond of the reference impact (its packing cached first).
# usage: bench/python_step.sh [THREADS=2] [REPEATS=3] [SCENARIO] [DURATION_S=1e-3]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
threads=${1:-2}
repeats=${2:-3}
scenario=${3:-$root/examples/impact-reference.toml}
duration=${4:-1e-3}
demcrete=${DEMCRETE:-$root/build/app/demcrete}
python=${PYTHON:-/usr/bin/python3}
export PYTHONPATH=${PYTHONPATH:-$root/build/python}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "date: $(date -I)  machine: $(nproc) cores  scenario: $scenario  threads: $threads  duration: $duration s"
sets=(--set "simulation.duration_s=$duration" --set simulation.vtk_every=-1)
for k in $(seq 1 "$repeats"); do
  "$demcrete" run "$scenario" --out "$work/cli-$k" --threads "$threads" --quiet "${sets[@]}"
  "$python" - "$scenario" "$duration" "$threads" "$work/py-$k" <<'PY'
import json, sys, time
import demcrete
scenario, duration, threads, out = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
sc = demcrete.Scenario.load(scenario, set={"simulation.duration_s": duration, "simulation.vtk_every": -1})
sim = demcrete.Simulation(sc, threads=threads, out=out)
while not sim.done:
    sim.step(1000)
sim.write()
PY
done
"$python" - "$work" "$repeats" <<'PY'
import json, statistics, sys
work, repeats = sys.argv[1], int(sys.argv[2])
ratios = []
for k in range(1, repeats + 1):
    cli = json.load(open(f"{work}/cli-{k}/summary.json"))["particle_steps_per_s"]
    py = json.load(open(f"{work}/py-{k}/summary.json"))["particle_steps_per_s"]
    ratios.append(py / cli)
    print(f"run {k}: CLI {cli:.4e}  Python {py:.4e} particle-steps/s  ratio {py / cli:.4f}")
print(f"median ratio Python / CLI: {statistics.median(ratios):.4f}")
PY
