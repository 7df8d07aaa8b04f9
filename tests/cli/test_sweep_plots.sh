# The sweep figures (tools/plot_sweep.py, tools/compare_sweeps.py) on a sweep folder
# written by hand: Fullard's limit is placed where the striking velocity over the
# limit crosses 1, linearly between points (at V/V_p = 0.8, 0.9, 1.2 for masses 100,
# 200, 300 kg: 200 + (1 - 0.9)/(1.2 - 0.9) x 100 = 233.33 kg), Li & Chen's depths are
# the points' own, the paper's Eq. 13 is left out beyond its x/d < 5, and both
# commands write their PNGs.
source "$(dirname "$0")/common.sh"
/usr/bin/python3 -c "import matplotlib" 2> /dev/null || { echo "SKIP: no matplotlib"; exit 0; }
sweep=$WORK/sweep
mkdir -p "$sweep"
cat > "$sweep/sweep.json" <<'JSON'
{"points": ["missile.mass_kg-100", "missile.mass_kg-200", "missile.mass_kg-300"],
 "scenario": "x.toml", "scenario_text": "", "set": [], "vary": ["missile.mass_kg=100,200,300"]}
JSON
echo "missile.mass_kg,status,max_penetration_m,perforated,residual_velocity_m_s,folder" > "$sweep/sweep.csv"
for row in "100 0.8 0.05 false 0 0.02" "200 0.9 0.08 false 0 0.04" "300 1.2 0.4 true 12.5 1.2"; do
  read -r mass ratio depth perforated residual eq13 <<< "$row"
  mkdir -p "$sweep/missile.mass_kg-$mass"
  limit=$(/usr/bin/python3 -c "print(90.0 / $ratio)")
  cat > "$sweep/missile.mass_kg-$mass/summary.json" <<JSON
{"type": "impact", "missile": {"velocity_m_s": 90.0, "mass_kg": $mass, "diameter_m": 0.2},
 "formulae": {"li_chen_x_m": $(/usr/bin/python3 -c "print(0.001 * $mass)"), "fullard_ballistic_limit_m_s": $limit,
              "li_chen_seed_eq13_x_m": $eq13},
 "slab": {"thickness_m": 0.4}}
JSON
  echo "$mass,completed,$depth,$perforated,$residual,missile.mass_kg-$mass" >> "$sweep/sweep.csv"
done
PYTHONPATH="$SRC/tools" /usr/bin/python3 - "$sweep" <<'PY' || fail "the empirical curves"
import sys
from demcrete_tools.plot_sweep import Sweep, empirical
sweep = Sweep(sys.argv[1])
xs, li_chen, eq13, thickness, limit, above = empirical(sweep.rows, sweep.x_key)
assert xs == [100.0, 200.0, 300.0], xs
assert [round(y, 9) for y in li_chen] == [0.1, 0.2, 0.3], li_chen
assert eq13 == [0.02, 0.04, None], eq13  # x/d = 0.1, 0.2, then 6 > 5: out of its range
assert thickness == 0.4, thickness
assert abs(limit - (200.0 + 100.0 / 3.0)) < 1e-9, limit
assert above, "heavier missiles perforate"
PY
/usr/bin/python3 "$SRC/tools/plot_sweep.py" "$sweep" --quiet || fail "plot_sweep.py"
[ -s "$sweep/plots/sweep_max_penetration_m.png" ] || fail "no sweep_max_penetration_m.png"
/usr/bin/python3 "$SRC/tools/compare_sweeps.py" "$WORK/both.png" "$sweep=first" "$sweep=second" > /dev/null \
  || fail "compare_sweeps.py"
[ -s "$WORK/both.png" ] || fail "no comparison figure"
status=0
/usr/bin/python3 "$SRC/tools/compare_sweeps.py" "$WORK/none.png" "$WORK/missing" 2> "$WORK/err" || status=$?
[ "$status" -eq 2 ] || fail "a missing sweep: exit status $status, expected 2"
echo "ok"
