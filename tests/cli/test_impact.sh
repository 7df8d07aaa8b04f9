# A small impact: a coarse reinforced slab, the missile starting 2 mm
# above it, 0.4 ms. tests/data/check_impact.py checks the physics (free flight
# before contact, impulse = momentum lost, deceleration, links breaking) and
# reads back every output file.
source "$(dirname "$0")/common.sh"
cp "$SRC/tests/data/small-impact.toml" "$WORK/small.toml"
export DEMCRETE_CACHE="$WORK/cache"
"$DEMCRETE" run "$WORK/small.toml" --out "$WORK/out" --threads 2 > "$WORK/stdout.txt" || fail "run failed: $(cat "$WORK/stdout.txt")"
grep -q "^impact: " "$WORK/stdout.txt" || fail "no impact result line"
n=$(($(wc -l < "$WORK/out/final.csv") - 1))
/usr/bin/python3 "$SRC/tests/data/check_outputs.py" "$WORK/out" "$n" links
/usr/bin/python3 "$SRC/tests/data/check_impact.py" "$WORK/out" 2.0 150.0 0.002
# tools/rear_face_mass.py: a row per particle snapshot; at the last one (the end) the
# concrete beyond the rear face is summary.json's scabbed_mass_kg, by the same rule.
/usr/bin/python3 "$SRC/tools/rear_face_mass.py" "$WORK/out" > "$WORK/rear.txt" || fail "rear_face_mass.py: exit $?"
/usr/bin/python3 - "$WORK/out/summary.json" "$WORK/rear.txt" "$WORK/out/vtk/particles.pvd" <<'PY' ||
import json, sys
scabbed = json.load(open(sys.argv[1]))["scabbed_mass_kg"]
rows = [l.split() for l in open(sys.argv[2]) if l[:1] == " " and l.split()[0][0].isdigit()]
snapshots = open(sys.argv[3]).read().count("<DataSet")
assert len(rows) == snapshots, f"{len(rows)} rows for {snapshots} snapshots"
last = float(rows[-1][3])
assert abs(last - scabbed) <= 0.05 + 0.01 * scabbed, f"{last} kg beyond the rear face, summary {scabbed}"
PY
  fail "rear_face_mass.py disagrees with the run"
