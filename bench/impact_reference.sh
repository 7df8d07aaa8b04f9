#!/usr/bin/env bash
# Wall time, particle-steps/s and phase table of the reference impact:
# examples/impact-reference.toml (or the scenario given) with the thread count
# given (default 2). The slab packing is cached, so build it once before timing.
# usage: bench/impact_reference.sh [THREADS=2] [SCENARIO] [extra --set options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
threads=${1:-2}
scenario=${2:-$root/examples/impact-reference.toml}
shift $(( $# > 2 ? 2 : $# ))
demcrete=${DEMCRETE:-$root/build/app/demcrete}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "date: $(date -I)  machine: $(nproc) cores  scenario: $scenario  threads: $threads"
"$demcrete" run "$scenario" --out "$work/out" --threads "$threads" "$@" | grep -v "^plots:"
python3 - "$work/out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"wall time {s['wall_s']:.1f} s for {s['steps']} steps, {s['simulated_time_s'] * 1e3:.3g} ms simulated, "
      f"{s['n_particles']} DEs: {s['particle_steps_per_s']:.3e} particle-steps/s")
PY
