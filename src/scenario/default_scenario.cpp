#include "scenario/default_scenario.hpp"

#include <cstddef>

// examples/impact-reference.toml's bytes and stem, compiled in at build time
// (cmake/embed_file.cmake, src/CMakeLists.txt): the default is that file, never a copy.
namespace demcrete::embedded {
extern const char default_scenario[];
extern const std::size_t default_scenario_size;
extern const char default_scenario_stem[];
}  // namespace demcrete::embedded

namespace demcrete {

// The embedded default (SPEC 7): impact-reference, the CEA-EDF slab of the
// paper hit at 151 m/s.
const std::string& default_scenario_toml() {
  static const std::string text(embedded::default_scenario, embedded::default_scenario_size);
  return text;
}

const std::string& default_scenario_label() {
  static const std::string label = embedded::default_scenario_stem;
  return label;
}

}  // namespace demcrete
