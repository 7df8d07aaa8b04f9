#!/usr/bin/env bash
# Writes tests/data/digests.txt: the SHA-256 of final.csv and series.csv of each
# case of tests/cli/digest_cases.sh (which holds their exact commands), run with
# the demcrete of build/ (or the binary given as $1), after checking that 1 and 2
# threads give the same bits. Run it when a change of round-off is intended, and
# commit the file with that change (docs/reliability.md, "Regression digests").
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
demcrete=${1:-$root/build/app/demcrete}
[ -x "$demcrete" ] || { echo "error: $demcrete: not built (tools/build.sh)" >&2; exit 2; }
source "$root/tests/cli/digest_cases.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
digests=$work/digests.txt
{
  echo "# SHA-256 of final.csv and series.csv of short runs, the same at 1 and 2 threads."
  echo "# Written by tools/refresh_digests.sh, checked by tests/cli/test_digests*.sh."
} > "$digests"
for name in "${DIGEST_CASES[@]}"; do
  digest_case "$name"
  echo "# $name: demcrete run ${DIGEST_ARGS[*]} --threads 1|2 --quiet" >> "$digests"
  for threads in 1 2; do
    echo "$name, $threads thread(s): demcrete run ${DIGEST_ARGS[*]} --threads $threads"
    run_digest_case "$demcrete" "$root" "$name" "$threads" "$work/$name-$threads"
  done
  for file in "${DIGEST_FILES[@]}"; do
    cmp -s "$work/$name-1/$file" "$work/$name-2/$file" \
      || { echo "error: $name $file differs between 1 and 2 threads; nothing written" >&2; exit 1; }
    digest_line "$name" "$file" "$work/$name-1" >> "$digests"
  done
done
if cmp -s "$digests" "$root/tests/data/digests.txt"; then
  echo "tests/data/digests.txt: unchanged"
else
  cp "$digests" "$root/tests/data/digests.txt"
  echo "tests/data/digests.txt: written"
  git -C "$root" diff --stat -- tests/data/digests.txt 2>/dev/null || true
fi
