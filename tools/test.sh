#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (the README's second command).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
"$root/tools/build.sh" --all "$root/build"
cd "$root/build"
# One OpenMP thread per test, tests side by side (a test that wants more threads,
# like the thread-count check, asks for them): no oversubscribed spinning threads.
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
ctest --output-on-failure -j "$(nproc)"
