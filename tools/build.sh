#!/usr/bin/env bash
# Configures (Release) and builds demcrete into build/, or the folder given as
# BUILD_DIR with extra CMake arguments after it:
#
#   tools/build.sh [--all | --target NAME...] [BUILD_DIR [CMAKE_ARGS...]]
#
# By default only the program, build/app/demcrete (the README's first command);
# --all builds everything, the test suite and the benchmarks with it (tools/test.sh,
# .ci/run); --target NAME (repeatable) builds those CMake targets.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
targets=(--target demcrete)
chosen=()
while [ $# -gt 0 ]; do
  case $1 in
    --all) targets=(); shift ;;
    --target)
      [ $# -ge 2 ] || { echo "error: tools/build.sh: --target needs a NAME" >&2; exit 2; }
      chosen+=("$2"); shift 2 ;;
    *) break ;;
  esac
done
[ ${#chosen[@]} -eq 0 ] || targets=(--target "${chosen[@]}")
build=${1:-$root/build}
shift || true
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j "$(nproc)" "${targets[@]}"
