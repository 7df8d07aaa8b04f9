#!/usr/bin/env bash
# The cost of the paper's Fig. 14: the thick slab's mass sweep with both laws
# (examples/thick-slab.toml and thick-slab-brittle.toml, masses 50-600 kg), then the
# figure. Prints each sweep's wall time, its slowest point and the total.
# The packing is cached after the first point; the folder is kept (OUT).
# usage: bench/fig14_sweep.sh [OUT=fig14] [JOBS=1] [THREADS=nproc]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-fig14}
jobs=${2:-1}
threads=${3:-$(nproc)}
demcrete=${DEMCRETE:-$root/build/app/demcrete}
masses=missile.mass_kg=50,100,150,200,250,300,350,400,500,600
echo "date: $(date -I)  machine: $(nproc) cores  jobs: $jobs  threads: $threads"
for law in hardening brittle; do
  scenario=$root/examples/thick-slab.toml
  [ "$law" = brittle ] && scenario=$root/examples/thick-slab-brittle.toml
  start=$(date +%s.%N)
  "$demcrete" sweep "$scenario" --vary "$masses" --jobs "$jobs" --threads "$threads" --quiet \
    --set simulation.vtk_every=-1 --out "$out/$law"
  end=$(date +%s.%N)
  /usr/bin/python3 - "$out/$law/sweep.csv" "$law" "$start" "$end" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
slowest = max(rows, key=lambda r: float(r["wall_s"] or 0))
print(f"{sys.argv[2]}: {len(rows)} points in {float(sys.argv[4]) - float(sys.argv[3]):.0f} s; "
      f"slowest {slowest['missile.mass_kg']} kg, {float(slowest['wall_s']):.0f} s "
      f"({float(slowest['simulated_time_s']) * 1e3:.3g} ms simulated)")
PY
done
/usr/bin/python3 "$root/tools/compare_sweeps.py" "$out/fig14.png" "$out/hardening=hardening law" \
  "$out/brittle=elastic-brittle law" --title "thick slab, 0.8 m, d = 0.2 m at 90 m/s"
