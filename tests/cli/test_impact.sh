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
