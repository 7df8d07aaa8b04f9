#!/usr/bin/env bash
# The bonded block past the caches: particle-steps/s with 1 and 2 threads
# (parallel efficiency), peak memory (maximum resident set size, /usr/bin/time -v)
# per DE, and whether final.csv is identical with 1 and 2 threads.
# usage: bench/scale.sh ["20000 80000 320000"] [STEPS=200]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
sizes=${1:-"20000 80000 320000"}
steps=${2:-200}
demcrete=${DEMCRETE:-$root/build/app/demcrete}
make_block=${MAKE_BLOCK:-$root/../shared/bench/make_block.py}
python=${PYTHON:-/usr/bin/python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$root/bench/block_scenario.sh"
echo "date: $(date -I)  machine: $(nproc) cores  steps: $steps  binary: $demcrete"
for n in $sizes; do
  write_block_scenario "$python" "$make_block" "$n" "$work" "$steps" "$steps"
  for t in 1 2; do
    rm -rf "$work/t$t"
    /usr/bin/time -v "$demcrete" run "$work/block.toml" --out "$work/t$t" --threads "$t" --quiet 2> "$work/time$t.txt" > /dev/null
  done
  cmp -s "$work/t1/final.csv" "$work/t2/final.csv" && same=yes || same=NO
  "$python" - "$work" "$same" <<'PY'
import json, re, sys
w, same = sys.argv[1], sys.argv[2]
s = [json.load(open(f"{w}/t{t}/summary.json")) for t in (1, 2)]
rss = [int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(f"{w}/time{t}.txt").read()).group(1)) * 1024 for t in (1, 2)]
n, links = s[0]["n_particles"], s[0]["n_links_initial"]
r1, r2 = s[0]["particle_steps_per_s"], s[1]["particle_steps_per_s"]
print(f"{n:7d} DEs {links:8d} links: 1 thread {r1:.3e}, 2 threads {r2:.3e} particle-steps/s, "
      f"efficiency {r2 / (2 * r1) * 100:.0f} %, peak RSS {rss[1] / 2**20:.0f} MiB = {rss[1] / n:.0f} B/DE, "
      f"final.csv 1 vs 2 threads identical: {same}")
PY
done
