# demcrete ballistic-limit on a small impact (a 10 kg missile on a coarse 0.1 m
# slab; it perforates at 200 m/s, not at 60): the bracket is as narrow as asked,
# the runs made obey it (not perforated at or below its low end, perforated at or
# above its high end), a perforating missile leaves slower than it came, and the
# search started again replays its runs without running any. Runs of 6 ms, up to
# 12 ms with --max-duration-s: a run that ends with the missile still moving in
# faster than 1 % of V0, not perforated, is undecided and run again for twice as
# long (at 60 m/s the missile is still moving in at 6 ms, and at rest before
# 12 ms); the table keeps the longest run of each value. Bad input: one line,
# exit 2, no folder.
source "$(dirname "$0")/common.sh"
export DEMCRETE_CACHE="$WORK/cache"
export DEMCRETE_TOOLS="$WORK/no-tools"
cp "$SRC/tests/data/small-impact.toml" "$WORK/small.toml"
# The material is pinned: the run lengths and the range above were chosen on it,
# and the test is of the search, not of the calibration.
common=(--set missile.mass_kg=10 --set simulation.duration_s=0.006 --set simulation.vtk_every=-1
        --set simulation.series_every=20 --set concrete.sigma_c1_pa=50e6 --set concrete.cohesion_pa=4e6)

bad() {  # fragment args...
  local fragment=$1 status=0
  shift
  "$DEMCRETE" ballistic-limit "$WORK/small.toml" --out "$WORK/bad" "$@" > /dev/null 2> "$WORK/bad.err" || status=$?
  [ "$status" -eq 2 ] || fail "ballistic-limit $*: exit status $status, expected 2"
  [ "$(wc -l < "$WORK/bad.err")" -eq 1 ] && grep -q "^error: .*$fragment" "$WORK/bad.err" ||
    fail "ballistic-limit $*: $(cat "$WORK/bad.err")"
  [ ! -e "$WORK/bad" ] || fail "ballistic-limit $*: the folder was created"
}
bad "missile.velocity_m_s or missile.mass_kg" --vary slab.fixed_border_m --range 1,2
bad "0 < LO < HI" --vary missile.velocity_m_s --range 200,60
bad "two numbers" --vary missile.velocity_m_s --range 60
bad "is searched" --vary missile.velocity_m_s --range 60,200 --set missile.velocity_m_s=100
bad "expected more than the runs' simulation.duration_s" --vary missile.velocity_m_s --range 60,200 "${common[@]}" \
  --max-duration-s 0.003
bad "set by simulation.steps" --vary missile.velocity_m_s --range 60,200 --set simulation.steps=100 \
  --max-duration-s 0.012

run_search() {  # out-file
  "$DEMCRETE" ballistic-limit "$WORK/small.toml" --vary missile.velocity_m_s --range 60,200 --tolerance 0.15 \
    --threads 2 --out "$WORK/bl" "${common[@]}" --max-duration-s 0.012 > "$1" ||
    fail "ballistic-limit failed: $(cat "$1")"
}
run_search "$WORK/first.out"
/usr/bin/python3 - "$WORK/bl" <<'PY' || fail "the search's result"
import csv, glob, json, os, sys
folder = sys.argv[1]
r = json.load(open(f"{folder}/ballistic_limit.json"))
lo, hi = r["bracket"]
assert r["outcome"] == "bracketed" and 60 <= lo < r["limit"] < hi <= 200, r
assert hi - lo <= 0.15 * 0.5 * (hi + lo), r
assert r["max_duration_s"] == 0.012, r
longer = glob.glob(f"{folder}/missile.velocity_m_s-*-duration_s-*")
rows = list(csv.DictReader(open(f"{folder}/sweep.csv")))
assert len(rows) + len(longer) == r["runs"] >= 3, (len(rows), longer, r)
assert len({row["missile.velocity_m_s"] for row in rows}) == len(rows), "a value twice in sweep.csv"

def outcome(summary, v0):  # the rule, from the run's own figures
    if summary["perforated"]: return "perforated"
    return "undecided" if summary["missile_final_velocity_m_s"] > 0.01 * v0 else "not_perforated"

for row in rows:
    v, perforated = float(row["missile.velocity_m_s"]), row["perforated"] == "true"
    assert row["status"] == "completed", row
    if v <= lo: assert not perforated, row
    if v >= hi: assert perforated, row
    if perforated: assert 0.0 < float(row["residual_velocity_m_s"]) < v, row
    s = json.load(open(f"{folder}/{row['folder']}/summary.json"))
    assert s["outcome"] == outcome(s, v), (row["folder"], s["outcome"])
    # Undecided only when the longest run allowed was made.
    assert s["outcome"] != "undecided" or s["simulated_time_s"] >= 0.012 * (1 - 1e-6), row
    assert (s["outcome"] == "undecided") == (v in r["undecided"]), (row["folder"], r["undecided"])
# At 60 m/s: still moving in at 6 ms, at rest (stopped by the rule) before 12 ms.
short = json.load(open(f"{folder}/missile.velocity_m_s-60/summary.json"))
assert short["outcome"] == "undecided" and short["missile_final_velocity_m_s"] > 0.6, short["outcome"]
assert abs(short["simulated_time_s"] - 0.006) < 1e-5, short["simulated_time_s"]
row60 = next(row for row in rows if float(row["missile.velocity_m_s"]) == 60)
assert row60["folder"] == "missile.velocity_m_s-60-duration_s-0.012", row60["folder"]
assert "came to rest" in row60["stop_reason"] and float(row60["simulated_time_s"]) < 0.012, row60
PY
grep -q "^ballistic limit: missile.velocity_m_s = " "$WORK/first.out" || fail "no result line: $(cat "$WORK/first.out")"
# Its plots, as the search draws them when tools/ is there (left out above).
/usr/bin/python3 "$SRC/tools/plot_sweep.py" "$WORK/bl" --quiet > "$WORK/plot.out" 2>&1 ||
  fail "plot_sweep.py on the search's folder: $(cat "$WORK/plot.out")"
ls "$WORK"/bl/plots/*.png > /dev/null 2>&1 || fail "no plot in $WORK/bl/plots: $(cat "$WORK/plot.out")"
run_search "$WORK/again.out"
! grep -q ": running" "$WORK/again.out" || fail "the search started again ran again: $(cat "$WORK/again.out")"
[ "$(grep '^ballistic limit' "$WORK/first.out")" = "$(grep '^ballistic limit' "$WORK/again.out")" ] ||
  fail "the replayed search gave another limit"
echo "ballistic-limit: ok"
