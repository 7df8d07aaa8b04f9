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
# The embedded default (a cohesive block thrown on a floor), shortened: link outputs.
"$DEMCRETE" run --out "$WORK/default" --quiet --set simulation.duration_s=0.001
n=$(($(wc -l < "$WORK/default/final.csv") - 1))
/usr/bin/python3 "$SRC/tests/data/check_outputs.py" "$WORK/default" "$n" links
