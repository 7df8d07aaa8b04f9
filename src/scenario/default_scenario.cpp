#include "scenario/default_scenario.hpp"

namespace demcrete {

// Until the impact scenario lands (issue 5), the default is a small generic run:
// a cohesive FCC concrete block thrown at 20 m/s onto a rigid floor.
const std::string& default_scenario_toml() {
  static const std::string text = R"(
[simulation]
type = "free"
name = "block-drop"
duration_s = 0.004
damping = 0.0
gravity = [0.0, 0.0, -9.81]
cohesive = true

[particles]
fcc_block_m = [0.2, 0.2, 0.2]
fcc_radius_m = 0.01
fcc_velocity_m_s = [0.0, 0.0, -20.0]

[concrete]
interaction_range = 1.2

[[walls]]
point_m = [0.0, 0.0, -0.0005]
normal = [0.0, 0.0, 1.0]
friction_deg = 20.0
)";
  return text;
}

const std::string& default_scenario_label() {
  static const std::string label = "block-drop";
  return label;
}

}  // namespace demcrete
