# The regression digests (docs/reliability.md, "Regression digests"): short runs
# whose final.csv and series.csv must keep their bits, at 1 thread and at 2.
# Sourced by tests/cli/test_digests.sh, tests/cli/test_digests_long.sh and
# tools/refresh_digests.sh; the digests are in tests/data/digests.txt.
#
# Both files hold physics only (no wall time, no version: those are in
# summary.json, which is not digested). No VTK, no checkpoint, no plots: they
# would cost time and change nothing that is digested.

DIGEST_FILES=(final.csv series.csv)

# digest_case CASE: sets DIGEST_ARGS to the scenario (relative to the source
# folder) and the options of `demcrete run` for CASE, besides --threads, --out
# and --quiet. These are the exact commands the digests are of.
digest_case() {
  case $1 in
    # The bonded FCC block crushed between two walls, 4,000 steps (256 DEs): links
    # through hardening, tension and rupture, wall contacts.
    bonded-block)
      DIGEST_ARGS=(tests/data/bonded-block.toml --set simulation.vtk_every=-1
                   --set simulation.checkpoint_every_steps=0) ;;
    # The hydrostatic cube (2,301 DEs), its first 10,000 steps: to 70 MPa, links
    # entering hardening, the first ruptures.
    hydrostatic)
      DIGEST_ARGS=(examples/hydrostatic.toml --set simulation.steps=10000 --set simulation.vtk_every=-1) ;;
    # The reference impact (39,023 DEs), its first 0.3 ms (698 steps): the missile
    # 18 mm in, links breaking under it.
    impact-reference)
      DIGEST_ARGS=(examples/impact-reference.toml --set simulation.duration_s=3e-4 --set simulation.vtk_every=-1) ;;
    *) return 1 ;;
  esac
}
DIGEST_CASES=(bonded-block hydrostatic impact-reference)

# The packings (the cube's, the slab's: 2 minutes to build) are cached where a
# `demcrete run` from the source folder caches them, or in $DEMCRETE_CACHE.
digest_cache() {  # src
  echo "${DEMCRETE_CACHE:-$1/cache/packings}"
}

# run_digest_case DEMCRETE SRC CASE THREADS OUT: runs CASE into the new folder OUT.
run_digest_case() {
  local demcrete=$1 src=$2 name=$3 threads=$4 out=$5
  digest_case "$name" || { echo "unknown digest case '$name'" >&2; return 1; }
  # No plots: their tools are not found there.
  DEMCRETE_CACHE=$(digest_cache "$src") DEMCRETE_TOOLS="$out.no-tools" \
    "$demcrete" run "$src/${DIGEST_ARGS[0]}" "${DIGEST_ARGS[@]:1}" --threads "$threads" --out "$out" --quiet
}

# digest_line CASE FILE OUT: "CASE FILE SHA256" of OUT/FILE.
digest_line() {
  echo "$1 $2 $(sha256sum < "$3/$2" | cut -d' ' -f1)"
}

# check_digests DEMCRETE SRC WORK CASE...: runs each CASE at 1 and 2 threads and
# compares the digests with tests/data/digests.txt; says which case and file moved.
check_digests() {
  local demcrete=$1 src=$2 work=$3
  shift 3
  local expected=$src/tests/data/digests.txt failures=0 name threads file want got
  for name in "$@"; do
    for threads in 1 2; do
      run_digest_case "$demcrete" "$src" "$name" "$threads" "$work/$name-$threads" \
        || { echo "FAIL: $name at $threads threads: the run failed" >&2; return 1; }
    done
    for file in "${DIGEST_FILES[@]}"; do
      want=$(grep -E "^$name $file [0-9a-f]{64}$" "$expected" | cut -d' ' -f3 || true)
      for threads in 1 2; do
        got=$(digest_line "$name" "$file" "$work/$name-$threads" | cut -d' ' -f3)
        if [ -z "$want" ]; then
          echo "FAIL: tests/data/digests.txt has no digest of $name $file" >&2
          failures=$((failures + 1))
          break
        elif [ "$got" != "$want" ]; then
          echo "FAIL: $name $file moved at $threads thread(s): sha256 $got, tests/data/digests.txt has $want" >&2
          failures=$((failures + 1))
        fi
      done
      if ! cmp -s "$work/$name-1/$file" "$work/$name-2/$file"; then
        echo "FAIL: $name $file differs between 1 and 2 threads: the results depend on the thread count (a bug," \
             "never a refresh)" >&2
        failures=$((failures + 1))
      fi
    done
  done
  if [ "$failures" -gt 0 ]; then
    echo "If the change of round-off is intended (a law, the order of a sum, the compiler), run" \
         "tools/refresh_digests.sh and commit tests/data/digests.txt with the change that moved it." >&2
    return 1
  fi
}
