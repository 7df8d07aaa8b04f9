// The scenario `demcrete run` runs with no argument (SPEC 7).
#pragma once
#include <string>

namespace demcrete {

// The text of examples/impact-reference.toml, byte for byte, as it was at build time.
const std::string& default_scenario_toml();
// Its stem, "impact-reference": the default name, and errors say "<embedded:impact-reference>".
const std::string& default_scenario_label();

}  // namespace demcrete
