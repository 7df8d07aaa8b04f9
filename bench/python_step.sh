#!/usr/bin/env bash
# The Python module's overhead: the same scenario stepped by `demcrete run` and by
# demcrete.Simulation.step from Python, alternated REPEATS times in one run, with the
# same thread count; prints each run's particle-steps/s (the CLI's from its summary.json;
# Python's over the wall time of its stepping loop, as Python sees it) and the median
# ratio Python / CLI; and, free of the machine's drift between runs, the share of
# Python's stepping time that the engine's loop itself took (its summary's wall_s).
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
engine_before, steps_before = sim.wall_s, sim.step_count
start = time.perf_counter()
while not sim.done:
    sim.step(1000)
stepping_s = time.perf_counter() - start  # as seen from Python: the module's own cost included
engine_s, steps = sim.wall_s - engine_before, sim.step_count - steps_before
summary = sim.write()
json.dump({"stepping_s": stepping_s, "steps": steps, "n_particles": summary["n_particles"],
           "engine_s": engine_s}, open(out + "/python_timing.json", "w"))
PY
done
"$python" - "$work" "$repeats" <<'PY'
import json, statistics, sys
work, repeats = sys.argv[1], int(sys.argv[2])
ratios, inside = [], []
for k in range(1, repeats + 1):
    cli = json.load(open(f"{work}/cli-{k}/summary.json"))["particle_steps_per_s"]
    t = json.load(open(f"{work}/py-{k}/python_timing.json"))
    py = t["n_particles"] * t["steps"] / t["stepping_s"]
    ratios.append(py / cli)
    inside.append(t["engine_s"] / t["stepping_s"])
    print(f"run {k}: CLI {cli:.4e}  Python {py:.4e} particle-steps/s  ratio {py / cli:.4f}  "
          f"(the engine's share of Python's stepping time {inside[-1]:.5f})")
print(f"median ratio Python / CLI: {statistics.median(ratios):.4f}")
print(f"median share of the stepping time spent in the engine, same process: {statistics.median(inside):.5f}")
PY
