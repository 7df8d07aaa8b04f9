# SIGKILL at random moments: a bonded block run is killed again and again, each
# time restarted from its last checkpoint (or from the start when it had none
# yet). After every kill each file the run left is whole and readable
# (tests/data/check_run_files.py); the run, finished at last, has final.csv and
# series.csv identical to the bit with a run never killed. Threads alternate
# between 1 and 2 from one restart to the next. usage as every CLI test; KILLS
# (default 30) sets how many kills in all.
source "$(dirname "$0")/common.sh"
target=${KILLS:-30}
sed -e 's/^steps = .*/steps = 3000/' -e 's/^vtk_every = .*/vtk_every = 250/' \
  -e 's/^checkpoint_every_steps = .*/checkpoint_every_steps = 20/' "$SRC/tests/data/bonded-block.toml" > "$WORK/block.toml"
# No plots (their tools are not found): a kill while the plots are drawn would
# hit a run already complete, and the kills are for the time loop.
export DEMCRETE_TOOLS="$WORK/no-tools"
"$DEMCRETE" run "$WORK/block.toml" --out "$WORK/ref" --threads 2 --quiet > /dev/null || fail "reference run"

kills=0 restarts=0 fresh=0 runs=0 threads=1
while [ "$kills" -lt "$target" ]; do
  dir="$WORK/run$runs"
  runs=$((runs + 1))
  while true; do
    if [ -e "$dir/checkpoint-0.h5" ]; then
      "$DEMCRETE" run --restart "$dir" --threads "$threads" --quiet > /dev/null 2> "$WORK/err" &
      restarts=$((restarts + 1))
    else
      rm -rf "$dir"
      "$DEMCRETE" run "$WORK/block.toml" --out "$dir" --threads "$threads" --quiet > /dev/null 2> "$WORK/err" &
      fresh=$((fresh + 1))
    fi
    pid=$!
    threads=$((3 - threads))
    # 0 to 2 s: before the first checkpoint, between two, while one is written, or too late.
    sleep "$((RANDOM % 2)).$((RANDOM % 10))$((RANDOM % 10))"
    if kill -KILL "$pid" 2> /dev/null; then
      wait "$pid" 2> /dev/null || true
      kills=$((kills + 1))
      /usr/bin/python3 "$SRC/tests/data/check_run_files.py" "$dir" 256 || fail "after kill $kills: a file is not whole"
      # Killed after its summary was written: the run is complete.
      grep -q '"completed": true' "$dir/summary.json" 2> /dev/null && break
    else
      wait "$pid" || fail "a run ended with status $?: $(cat "$WORK/err")"
      break
    fi
  done
  cmp "$WORK/ref/final.csv" "$dir/final.csv" || fail "run $runs: final.csv differs from the run never killed"
  cmp "$WORK/ref/series.csv" "$dir/series.csv" || fail "run $runs: series.csv differs from the run never killed"
  grep -q '"completed": true' "$dir/summary.json" || fail "run $runs: summary.json lacks completed: true"
done
echo "kills: $kills in $runs runs; $restarts restarts from a checkpoint, $fresh starts from t = 0; every run identical to the run never killed"
echo "1 passed, 0 failed"
