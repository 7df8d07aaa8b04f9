# A sweep split over the tasks of a job array: `--prepare` writes the folder and
# lists its points, each task runs `--point K` (here two at once, as two array
# tasks would), `--collect` writes sweep.csv from what has finished. Each point has
# the bits of `demcrete run` with the same overrides; a finished point is not run
# again; a point held by another process (this host or another) is refused, not
# run twice; misuse is one line and exit 2 before any work.
source "$(dirname "$0")/common.sh"
export DEMCRETE_CACHE="$WORK/cache"
export DEMCRETE_TOOLS="$WORK/no-tools"  # no plots: not what is tested here
cp "$SRC/tests/data/small-impact.toml" "$WORK/small.toml"
common=(--set simulation.steps=300 --set simulation.vtk_every=-1)
grid=(--vary missile.velocity_m_s=100,200)
sweep() { "$DEMCRETE" sweep "$WORK/small.toml" "${grid[@]}" "${common[@]}" --out "$WORK/array" "$@"; }

refused() {  # expected-fragment args...
  local fragment=$1 status=0
  shift
  sweep "$@" > "$WORK/bad.out" 2> "$WORK/bad.err" || status=$?
  [ "$status" -eq 2 ] || fail "sweep $*: exit status $status, expected 2 ($(cat "$WORK/bad.err"))"
  [ "$(wc -l < "$WORK/bad.err")" -eq 1 ] || fail "sweep $*: not one line: $(cat "$WORK/bad.err")"
  grep -q "^error: .*$fragment" "$WORK/bad.err" || fail "sweep $*: '$fragment' not in: $(cat "$WORK/bad.err")"
}
refused "no prepared sweep" --point 1
[ ! -e "$WORK/array" ] || fail "--point on an unprepared folder created it"
refused "no prepared sweep" --collect
refused "at most one" --prepare --collect
refused "at most one" --point 1 --collect

sweep --prepare > "$WORK/prepare.out" || fail "--prepare failed"
printf '1 missile.velocity_m_s-100\n2 missile.velocity_m_s-200\n' | cmp -s - "$WORK/prepare.out" ||
  fail "--prepare's list: $(cat "$WORK/prepare.out")"
[ -f "$WORK/array/sweep.json" ] || fail "--prepare wrote no manifest"
[ ! -e "$WORK/array/missile.velocity_m_s-100" ] || fail "--prepare ran a point"
refused "from 1 to 2" --point 3
refused "jobs does not apply" --point 1 --jobs 2
status=0
"$DEMCRETE" sweep "$WORK/small.toml" --vary missile.velocity_m_s=100,300 "${common[@]}" --out "$WORK/array" --point 1 \
  > /dev/null 2> "$WORK/other.err" || status=$?
[ "$status" -eq 2 ] && grep -q "holds another sweep" "$WORK/other.err" || fail "another sweep's point: $(cat "$WORK/other.err")"

# A point held by a live process on this host, or by one on another host: refused.
sleep 60 &
holder=$!
echo "$holder $HOSTNAME" > "$WORK/array/.demcrete-point-missile.velocity_m_s-200.lock"
refused "point missile.velocity_m_s-200 is running elsewhere: held by pid $holder " --point 2
echo "12345 another-host" > "$WORK/array/.demcrete-point-missile.velocity_m_s-200.lock"
refused "held by pid 12345 on another-host .*remove the file" --point 2
kill "$holder"
wait "$holder" 2> /dev/null || true
# A lock left by a process that is gone is taken over.
echo "$holder $HOSTNAME" > "$WORK/array/.demcrete-point-missile.velocity_m_s-200.lock"

# The two tasks at once.
sweep --point 2 --threads 1 --quiet > "$WORK/p2.out" 2>&1 &
task2=$!
sweep --point 1 --threads 1 --quiet > "$WORK/p1.out" 2>&1 || fail "--point 1 failed: $(cat "$WORK/p1.out")"
wait "$task2" || fail "--point 2 failed: $(cat "$WORK/p2.out")"
[ ! -e "$WORK/array/sweep.csv" ] || fail "a task wrote sweep.csv (the collection's to write)"
ls -a "$WORK/array" | grep -q "\.lock$" && fail "a lock was left: $(ls -a "$WORK/array")"

for v in 100 200; do
  "$DEMCRETE" run "$WORK/small.toml" --out "$WORK/direct-$v" --threads 2 --quiet "${common[@]}" \
    --set "missile.velocity_m_s=$v" > /dev/null || fail "direct run at $v failed"
  for f in final.csv series.csv; do
    cmp -s "$WORK/direct-$v/$f" "$WORK/array/missile.velocity_m_s-$v/$f" || fail "point $v: $f differs from demcrete run's"
  done
done

# A finished point is not run again.
stamp=$(stat -c %Y.%s "$WORK/array/missile.velocity_m_s-100/summary.json")
sweep --point 1 > "$WORK/again.out" || fail "--point 1 again failed"
grep -q "missile.velocity_m_s-100: already finished" "$WORK/again.out" || fail "again: $(cat "$WORK/again.out")"
[ "$(stat -c %Y.%s "$WORK/array/missile.velocity_m_s-100/summary.json")" = "$stamp" ] || fail "the finished point ran again"

# The collection: the table of both, run nothing.
sweep --collect --quiet || fail "--collect failed"
[ "$(grep -c ',completed,' "$WORK/array/sweep.csv")" -eq 2 ] || fail "sweep.csv: $(cat "$WORK/array/sweep.csv")"
[ "$(stat -c %Y.%s "$WORK/array/missile.velocity_m_s-100/summary.json")" = "$stamp" ] || fail "--collect ran a point"

# A collection with a point not run: its row says so (running while a process holds
# its lock), exit 1.
"$DEMCRETE" sweep "$WORK/small.toml" "${grid[@]}" "${common[@]}" --out "$WORK/half" --prepare > /dev/null
"$DEMCRETE" sweep "$WORK/small.toml" "${grid[@]}" "${common[@]}" --out "$WORK/half" --point 1 --quiet ||
  fail "half: --point 1 failed"
sleep 60 &
holder=$!
echo "$holder $HOSTNAME" > "$WORK/half/.demcrete-point-missile.velocity_m_s-200.lock"
"$DEMCRETE" sweep "$WORK/small.toml" "${grid[@]}" "${common[@]}" --out "$WORK/half" --collect --quiet 2> /dev/null || true
grep -q "^200,running," "$WORK/half/sweep.csv" || fail "a point held by a live process: $(cat "$WORK/half/sweep.csv")"
kill "$holder"
wait "$holder" 2> /dev/null || true
status=0
"$DEMCRETE" sweep "$WORK/small.toml" "${grid[@]}" "${common[@]}" --out "$WORK/half" --collect --quiet 2> "$WORK/half.err" ||
  status=$?
[ "$status" -eq 1 ] || fail "a collection with a point not run: exit status $status, expected 1"
grep -q "1 point not finished" "$WORK/half.err" || fail "half: $(cat "$WORK/half.err")"
grep -q "^200,missing," "$WORK/half/sweep.csv" || fail "half: sweep.csv: $(cat "$WORK/half/sweep.csv")"
[ ! -e "$WORK/half/missile.velocity_m_s-200" ] || fail "--collect ran the missing point"

# examples/slurm/submit-sweep.sh, with an sbatch that runs each job here at once
# (the array's tasks one after the other) and prints its id.
mkdir -p "$WORK/bin"
cat > "$WORK/bin/sbatch" <<'FAKE'
#!/usr/bin/env bash
array="" id=$((RANDOM + 1000))
while [ $# -gt 0 ] && [ "${1#--}" != "$1" ]; do
  case "$1" in --array=*) array=${1#--array=} ;; esac
  shift
done
script=$1
shift
echo "$id"
if [ -n "$array" ]; then
  for task in $(seq "${array%-*}" "${array#*-}"); do
    SLURM_ARRAY_TASK_ID=$task SLURM_CPUS_PER_TASK=1 bash "$script" "$@" > /dev/null 2>&1 || echo "task $task failed" >&2
  done
else
  bash "$script" "$@" > /dev/null 2>&1 || echo "job failed" >&2
fi
FAKE
chmod +x "$WORK/bin/sbatch"
(cd "$WORK" && PATH="$WORK/bin:$PATH" DEMCRETE="$DEMCRETE" bash "$SRC/examples/slurm/submit-sweep.sh" slurm small.toml \
  "${grid[@]}" "${common[@]}" > "$WORK/submit.out" 2> "$WORK/submit.err") || fail "submit-sweep.sh: $(cat "$WORK/submit.err")"
[ ! -s "$WORK/submit.err" ] || fail "submit-sweep.sh: $(cat "$WORK/submit.err")"
grep -q "submitted: 2 points as job array" "$WORK/submit.out" || fail "submit-sweep.sh: $(cat "$WORK/submit.out")"
[ "$(grep -c ',completed,' "$WORK/slurm/sweep.csv")" -eq 2 ] || fail "slurm: sweep.csv: $(cat "$WORK/slurm/sweep.csv")"
cmp -s "$WORK/direct-200/final.csv" "$WORK/slurm/missile.velocity_m_s-200/final.csv" || fail "slurm: final.csv differs"
status=0
(cd "$WORK" && PATH="$WORK/bin:$PATH" DEMCRETE="$DEMCRETE" bash "$SRC/examples/slurm/submit-sweep.sh" bad small.toml \
  --vary missile.velocity_m_s=100,-5e9 > /dev/null 2> "$WORK/submit-bad.err") || status=$?
[ "$status" -eq 2 ] && [ ! -e "$WORK/bad" ] || fail "submit-sweep.sh with bad input: exit $status, $(cat "$WORK/submit-bad.err")"
echo "sweep array: ok"
