// The scenario `demcrete run` runs with no argument (SPEC 7).
#pragma once
#include <string>

namespace demcrete {

const std::string& default_scenario_toml();
const std::string& default_scenario_label();

}  // namespace demcrete
