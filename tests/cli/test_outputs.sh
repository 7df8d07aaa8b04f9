# Every output file is written and readable: JSON and CSV parsed, VTK read by VTK itself.
source "$(dirname "$0")/common.sh"
python3 "$SRC/tests/data/make_cloud.py" 200 "$WORK/cloud.csv" 5
write_box_scenario "$WORK/box.toml" cloud.csv 200
"$DEMCRETE" run "$WORK/box.toml" --out "$WORK/out" > "$WORK/stdout.txt"
grep -q "^Performance:" "$WORK/stdout.txt" || fail "no performance line"
grep -q "^Neighbour" "$WORK/stdout.txt" || fail "no phase table"
# Continue from final.csv: it is a valid import file.
sed "s|cloud.csv|out/final.csv|" "$WORK/box.toml" > "$WORK/continue.toml"
"$DEMCRETE" run "$WORK/continue.toml" --out "$WORK/out2" --quiet --set simulation.steps=10
/usr/bin/python3 "$SRC/tests/data/check_outputs.py" "$WORK/out" 200
# The embedded default (impact-reference) on a small slab, 0.1 ms: the impact
# outputs with links, the missile and the sections.
export DEMCRETE_CACHE="$WORK/cache"
"$DEMCRETE" run --out "$WORK/default" --quiet --set simulation.duration_s=0.0001 --set "slab.size_m=[0.4, 0.4, 0.1]" \
  --set slab.fixed_border_m=0.05 --set rebar.bars_per_layer=6 --set rebar.des_per_bar=36 --set rebar.cover_m=0.012 \
  --set packing.r_min_m=0.008 --set packing.r_max_m=0.016 --set missile.diameter_m=0.1 --set missile.mass_kg=2 \
  --set simulation.vtk_every=100
grep -q '"scenario": "impact-reference"' "$WORK/default/summary.json" || fail "the default is not impact-reference"
n=$(($(wc -l < "$WORK/default/final.csv") - 1))
/usr/bin/python3 "$SRC/tests/data/check_outputs.py" "$WORK/default" "$n" links
