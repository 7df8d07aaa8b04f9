# Runs with 1 and 2 threads give bit-identical final.csv and series.csv.
source "$(dirname "$0")/common.sh"
python3 "$SRC/tests/data/make_cloud.py" 400 "$WORK/cloud.csv" 3
write_box_scenario "$WORK/box.toml" cloud.csv 1500
"$DEMCRETE" run "$WORK/box.toml" --out "$WORK/t1" --threads 1 --quiet --set simulation.vtk_every=-1
"$DEMCRETE" run "$WORK/box.toml" --out "$WORK/t2" --threads 2 --quiet --set simulation.vtk_every=-1
cmp "$WORK/t1/final.csv" "$WORK/t2/final.csv" || fail "final.csv differs between 1 and 2 threads"
cmp "$WORK/t1/series.csv" "$WORK/t2/series.csv" || fail "series.csv differs between 1 and 2 threads"
grep -q '"threads": 2' "$WORK/t2/summary.json" || fail "summary.json does not report 2 threads"
# Something happened: the DEs moved.
cmp -s "$WORK/cloud.csv" "$WORK/t1/final.csv" && fail "final.csv equals the input"
echo "1 passed, 0 failed"
