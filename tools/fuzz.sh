#!/usr/bin/env bash
# Builds the libFuzzer harnesses of the input readers (clang++, AddressSanitizer
# + UndefinedBehaviorSanitizer) into build-fuzz/ (or $DEMCRETE_FUZZ_BUILD) and
# runs each one for SECONDS (default 20) from its seed corpus in
# tests/fuzz/corpus/<harness>/. New inputs go to a temporary folder, never into
# the repository. Exits non-zero when a harness finds a crash, a leak, a hang
# (an input over 10 s) or a broken property; the input is left in the build folder.
#
#   tools/fuzz.sh [SECONDS] [HARNESS...]     harnesses: scenario particles_csv history_csv formula
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-20}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(scenario particles_csv history_csv formula)
build=${DEMCRETE_FUZZ_BUILD:-$root/build-fuzz}
CXX=clang++ cmake -S "$root" -B "$build" -DDEMCRETE_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)" >/dev/null
for harness in "${harnesses[@]}"; do
  work=$(mktemp -d)
  log="$build/fuzz_$harness.log"
  set +e
  (cd "$build" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/tests/fuzz/fuzz_$harness" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 "$work" "$root/tests/fuzz/corpus/$harness" > "$log" 2>&1)
  status=$?
  set -e
  rm -rf "$work"
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz_$harness: $runs inputs in ${seconds} s, status $status ($log)"
  if [ "$status" -ne 0 ]; then
    grep -E "ERROR|fuzz property|SUMMARY|Test unit written" "$log" | head -5 >&2
    exit 1
  fi
done
