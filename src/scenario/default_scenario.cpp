#include "scenario/default_scenario.hpp"

namespace demcrete {

// The embedded default (SPEC 7): impact-reference, the CEA-EDF slab of the
// paper hit at 151 m/s. examples/impact-reference.toml holds the same text.
const std::string& default_scenario_toml() {
  static const std::string text = R"(# impact-reference (SPEC 5): the CEA-EDF reference slab, 1.46 x 1.46 x 0.208 m,
# four rebar grids of 32 bars of 10 mm (17,408 steel DEs), lateral borders fixed
# over 10 cm, a flat-nosed rigid missile of 34.5 kg and 0.278 m at 151 m/s
# starting against the front face. Every other key keeps its calibrated default.
[simulation]
type = "impact"
name = "impact-reference"
duration_s = 0.02         # SPEC 5: at least 11 ms; stops earlier once the missile has rested 1 ms or left the slab
damping = 0.1
dt_safety = 0.5         # half the stability bound: docs/model.md (0.25 changes the penetration by 0.1 %)
seed = 1

[slab]
size_m = [1.46, 1.46, 0.208]
fixed_border_m = 0.10

[rebar]
bars_per_layer = 32
des_per_bar = 136
bar_radius_m = 0.005
cover_m = 0.02

[packing]
r_min_m = 0.005
r_max_m = 0.02

[missile]
mass_kg = 34.5
diameter_m = 0.278
velocity_m_s = 151.0
nose = "flat"
friction_deg = 20.0
)";
  return text;
}

const std::string& default_scenario_label() {
  static const std::string label = "impact-reference";
  return label;
}

}  // namespace demcrete
