# A small impact: a coarse reinforced slab, the missile starting 2 mm
# above it, 0.4 ms. tests/data/check_impact.py checks the physics (free flight
# before contact, impulse = momentum lost, deceleration, links breaking) and
# reads back every output file.
source "$(dirname "$0")/common.sh"
cat > "$WORK/small.toml" <<'TOML'
[simulation]
type = "impact"
name = "small-impact"
duration_s = 0.0004
damping = 0.1
series_every = 1
vtk_every = 400
[slab]
size_m = [0.4, 0.4, 0.1]
fixed_border_m = 0.05
[rebar]
bars_per_layer = 6
des_per_bar = 36
cover_m = 0.012
[packing]
r_min_m = 0.008
r_max_m = 0.016
[missile]
mass_kg = 2.0
diameter_m = 0.1
velocity_m_s = 150.0
standoff_m = 0.002
TOML
export DEMCRETE_CACHE="$WORK/cache"
"$DEMCRETE" run "$WORK/small.toml" --out "$WORK/out" --threads 2 > "$WORK/stdout.txt" || fail "run failed: $(cat "$WORK/stdout.txt")"
grep -q "^impact: " "$WORK/stdout.txt" || fail "no impact result line"
n=$(($(wc -l < "$WORK/out/final.csv") - 1))
/usr/bin/python3 "$SRC/tests/data/check_outputs.py" "$WORK/out" "$n" links
/usr/bin/python3 "$SRC/tests/data/check_impact.py" "$WORK/out" 2.0 150.0 0.002
