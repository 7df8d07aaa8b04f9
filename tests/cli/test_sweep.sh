# demcrete sweep on a small impact, two missile velocities: every point is the
# run `demcrete run` makes with the same overrides (the same bits), sweep.csv
# holds each point's summary figures, the penetration obeys kinematics
# (0 < p <= v T - standoff: the missile only slows down once it touches), and a
# sweep stopped by SIGTERM and started again skips its finished point and
# continues the other from its checkpoint to the same bits; killed by SIGKILL, the
# point it was running is left to its orphaned run. Bad --vary lists:
# one error line, exit 2, no folder.
source "$(dirname "$0")/common.sh"
export DEMCRETE_CACHE="$WORK/cache"
export DEMCRETE_TOOLS="$WORK/no-tools"  # no plots: not what is tested here
cp "$SRC/tests/data/small-impact.toml" "$WORK/small.toml"
common=(--set simulation.steps=300 --set simulation.vtk_every=-1 --set simulation.checkpoint_every_steps=50)

# Bad input: one line, exit 2, nothing created.
bad() {  # expected-fragment args...
  local fragment=$1 status=0
  shift
  "$DEMCRETE" sweep "$WORK/small.toml" --out "$WORK/bad" "$@" > "$WORK/bad.out" 2> "$WORK/bad.err" || status=$?
  [ "$status" -eq 2 ] || fail "sweep $*: exit status $status, expected 2"
  [ "$(wc -l < "$WORK/bad.err")" -eq 1 ] || fail "sweep $*: not one line: $(cat "$WORK/bad.err")"
  grep -q "^error: .*$fragment" "$WORK/bad.err" || fail "sweep $*: '$fragment' not in: $(cat "$WORK/bad.err")"
  [ ! -e "$WORK/bad" ] || fail "sweep $*: the folder was created"
}
bad "expected KEY=V1,V2" --vary missile.velocity_m_s
bad "plain scalar" --vary "missile.velocity_m_s=100,../x"
bad "given twice" --vary missile.velocity_m_s=100,100
bad "both varied and set" --vary missile.velocity_m_s=100 --set missile.velocity_m_s=120
bad "varied twice" --vary missile.velocity_m_s=100 --vary missile.velocity_m_s=200
bad "missile.velocity_m_s" --vary missile.velocity_m_s=100,-5e9   # out of its bounds, found before any work
bad "unknown key" --vary missile.colour=1,2

# A whole sweep, two jobs at a time.
"$DEMCRETE" sweep "$WORK/small.toml" --vary missile.velocity_m_s=100,200 --jobs 2 --threads 2 --out "$WORK/sweep" \
  "${common[@]}" > "$WORK/sweep.out" || fail "sweep failed: $(cat "$WORK/sweep.out")"
for v in 100 200; do
  point="$WORK/sweep/missile.velocity_m_s-$v"
  grep -q '"completed": true' "$point/summary.json" || fail "point $v did not complete"
  "$DEMCRETE" run "$WORK/small.toml" --out "$WORK/direct-$v" --threads 1 --quiet "${common[@]}" \
    --set "missile.velocity_m_s=$v" > /dev/null || fail "direct run at $v failed"
  for f in final.csv series.csv; do
    cmp -s "$WORK/direct-$v/$f" "$point/$f" || fail "point $v: $f differs from demcrete run's"
  done
done
/usr/bin/python3 - "$WORK/sweep" <<'PY' || fail "sweep.csv"
import csv, json, math, sys
folder = sys.argv[1]
rows = list(csv.DictReader(open(f"{folder}/sweep.csv")))
assert [r["missile.velocity_m_s"] for r in rows] == ["100", "200"], rows
masses = set()
for r in rows:
    s = json.load(open(f"{folder}/{r['folder']}/summary.json"))
    assert r["status"] == "completed", r
    for key in ("max_penetration_m", "slab_mass_kg", "simulated_time_s", "residual_velocity_m_s"):
        assert math.isclose(float(r[key]), s[key], rel_tol=1e-15, abs_tol=0.0), (key, r[key], s[key])
    assert r["perforated"] == ("true" if s["perforated"] else "false")
    v, T, standoff = float(r["missile.velocity_m_s"]), float(r["simulated_time_s"]), 0.002
    p = float(r["max_penetration_m"])
    assert 0.0 < p <= v * T - standoff, (v, T, p)
    masses.add(r["slab_mass_kg"])
assert len(masses) == 1, masses  # the same slab at every point
p100, p200 = (float(r["max_penetration_m"]) for r in rows)
assert p200 > p100, (p100, p200)
PY

# Stopped by SIGTERM while its second point runs, then started again.
"$DEMCRETE" sweep "$WORK/small.toml" --vary missile.velocity_m_s=100,200 --jobs 1 --threads 1 --out "$WORK/stop" \
  "${common[@]}" > "$WORK/stop.out" 2> "$WORK/stop.err" &
pid=$!
second="$WORK/stop/missile.velocity_m_s-200"
for _ in $(seq 1500); do [ -e "$second/checkpoint-0.h5" ] && break; sleep 0.02; done
[ -e "$second/checkpoint-0.h5" ] || fail "the second point never checkpointed"
kill -TERM "$pid"
status=0
wait "$pid" || status=$?
[ "$status" -eq 143 ] || fail "stopped sweep: exit status $status, expected 143 ($(cat "$WORK/stop.err"))"
grep -q "missing\|stopped" "$WORK/stop/sweep.csv" || fail "the stopped sweep's table shows no unfinished point"
first_summary=$(stat -c %Y.%s "$WORK/stop/missile.velocity_m_s-100/summary.json")
"$DEMCRETE" sweep "$WORK/small.toml" --vary missile.velocity_m_s=100,200 --jobs 1 --threads 2 --out "$WORK/stop" \
  "${common[@]}" > "$WORK/resume.out" || fail "resumed sweep failed: $(cat "$WORK/resume.out")"
grep -q "1 finished, 1 to run" "$WORK/resume.out" || fail "the finished point was not skipped: $(cat "$WORK/resume.out")"
grep -q "missile.velocity_m_s-200: continued" "$WORK/resume.out" || fail "the stopped point was not continued"
[ "$(stat -c %Y.%s "$WORK/stop/missile.velocity_m_s-100/summary.json")" = "$first_summary" ] || fail "the finished point ran again"
for f in final.csv series.csv; do
  cmp -s "$WORK/direct-200/$f" "$second/$f" || fail "the continued point's $f differs from demcrete run's"
done
[ "$(grep -c ',completed,' "$WORK/stop/sweep.csv")" -eq 2 ] || fail "sweep.csv: $(cat "$WORK/stop/sweep.csv")"

# Stopped by SIGTERM while its first point runs, with another still to run: the
# sweep passes the signal on, starts no other point and returns (143) once the
# running one has checkpointed.
"$DEMCRETE" sweep "$WORK/small.toml" --vary missile.velocity_m_s=100,200 --jobs 1 --threads 1 --out "$WORK/early" \
  --set simulation.steps=1500 --set simulation.vtk_every=-1 --set simulation.checkpoint_every_steps=50 \
  > /dev/null 2> "$WORK/early.err" &
pid=$!
for _ in $(seq 1500); do [ -e "$WORK/early/missile.velocity_m_s-100/checkpoint-0.h5" ] && break; sleep 0.02; done
kill -TERM "$pid" || fail "early SIGTERM: the sweep ended before the signal"
for _ in $(seq 3000); do kill -0 "$pid" 2> /dev/null || break; sleep 0.02; done
if kill -0 "$pid" 2> /dev/null; then kill -KILL "$pid"; fail "early SIGTERM: the sweep did not return within 60 s"; fi
status=0
wait "$pid" || status=$?
[ "$status" -eq 143 ] || fail "early SIGTERM: exit status $status, expected 143 ($(cat "$WORK/early.err"))"
[ ! -e "$WORK/early/missile.velocity_m_s-200" ] || fail "early SIGTERM: the second point was started"
grep -q "^100,stopped," "$WORK/early/sweep.csv" || fail "early SIGTERM: sweep.csv: $(cat "$WORK/early/sweep.csv")"

# Killed by SIGKILL while its point runs: the run goes on, orphaned, and holds the
# point's lock; the sweep started again leaves the point to it (no second process in
# its folder), and once the orphan has finished, the sweep finds the point done.
long=(--vary missile.velocity_m_s=100 --set simulation.steps=1500 --set simulation.vtk_every=-1
      --set simulation.checkpoint_every_steps=50 --jobs 1 --threads 1 --out "$WORK/killed")
"$DEMCRETE" sweep "$WORK/small.toml" "${long[@]}" > /dev/null 2>&1 &
pid=$!
point="$WORK/killed/missile.velocity_m_s-100"
for _ in $(seq 1500); do [ -e "$point/checkpoint-0.h5" ] && break; sleep 0.02; done
[ -e "$point/checkpoint-0.h5" ] || fail "SIGKILL: the point never checkpointed"
kill -KILL "$pid"
wait "$pid" 2> /dev/null || true
lock="$WORK/killed/.demcrete-point-missile.velocity_m_s-100.lock"
orphan=$(cut -d' ' -f1 "$lock")
[ "$orphan" != "$pid" ] && kill -0 "$orphan" || fail "SIGKILL: the lock does not name the running point ($(cat "$lock"), sweep $pid)"
status=0
"$DEMCRETE" sweep "$WORK/small.toml" "${long[@]}" > "$WORK/killed.out" 2> "$WORK/killed.err" || status=$?
# Exit 1 (a point not finished), or 0 if the orphan finished meanwhile.
[ "$status" -le 1 ] || fail "SIGKILL: the sweep started again exited $status: $(cat "$WORK/killed.err")"
grep -q "missile.velocity_m_s-100: skipped (.*running elsewhere: held by pid $orphan" "$WORK/killed.out" ||
  fail "SIGKILL: the orphan's point was not left to it: $(cat "$WORK/killed.out")"
running() { [ -r "/proc/$1/stat" ] && ! grep -q ') Z' "/proc/$1/stat"; }  # a zombie has ended
for _ in $(seq 3000); do running "$orphan" || break; sleep 0.02; done
running "$orphan" && fail "SIGKILL: the orphaned point never finished"
"$DEMCRETE" sweep "$WORK/small.toml" "${long[@]}" > "$WORK/killed2.out" || fail "SIGKILL: the last sweep failed"
grep -q "1 finished, 0 to run" "$WORK/killed2.out" || fail "SIGKILL: $(cat "$WORK/killed2.out")"
grep -q ',completed,' "$WORK/killed/sweep.csv" || fail "SIGKILL: sweep.csv: $(cat "$WORK/killed/sweep.csv")"
[ ! -e "$point.interrupted-1" ] || fail "SIGKILL: the orphan's folder was set aside"

# Another sweep's folder is refused.
status=0
"$DEMCRETE" sweep "$WORK/small.toml" --vary missile.velocity_m_s=100,300 --out "$WORK/stop" "${common[@]}" \
  > /dev/null 2> "$WORK/other.err" || status=$?
[ "$status" -eq 2 ] && grep -q "holds another sweep" "$WORK/other.err" || fail "another sweep's folder: $(cat "$WORK/other.err")"
echo "sweep: ok"
