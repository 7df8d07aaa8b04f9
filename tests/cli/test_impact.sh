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
# tools/section_states.py: the concrete links of a section by state, every one counted once.
/usr/bin/python3 "$SRC/tools/section_states.py" "$WORK/out/sections/links_t0.350ms.csv" > "$WORK/states.txt" ||
  fail "section_states.py: exit $?"
/usr/bin/python3 - "$WORK/out/sections/links_t0.350ms.csv" "$WORK/states.txt" <<'PY' ||
import csv, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")) if r["steel"] != "1"]
lines = open(sys.argv[2]).read().splitlines()
counted = sum(int(l.split()[1]) for l in lines[2:] if len(l.split()) == 3 and l.split()[1].isdigit())
ever = sum(int(l.split()[2]) for l in lines[2:] if len(l.split()) == 3 and l.split()[1].isdigit())
assert counted == len(rows), f"{counted} links counted, {len(rows)} in the section"
assert ever == sum(r["ever_hardened"] == "1" for r in rows), "ever hardened"
PY
  fail "section_states.py miscounts the section"
