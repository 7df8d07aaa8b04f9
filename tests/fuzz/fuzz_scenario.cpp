// The scenario loader with --set: the input is a TOML scenario, optionally
// followed by a line "--set" and one KEY=VALUE per line after it.
#include <cmath>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "io/input_bounds.hpp"
#include "io/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace demcrete;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const auto marker = input.find("\n--set\n");
  const std::string toml(input.substr(0, marker));
  std::vector<std::string> sets;
  if (marker != std::string_view::npos) {
    std::string_view rest = input.substr(marker + 7);
    while (!rest.empty()) {
      const auto newline = rest.find('\n');
      sets.emplace_back(rest.substr(0, newline));
      if (newline == std::string_view::npos) break;
      rest.remove_prefix(newline + 1);
    }
  }
  try {
    const Scenario s = load_scenario_text(toml, "fuzz", "/nonexistent-demcrete-fuzz", sets);
    const Params& p = s.params;
    fuzz::check(bounds::is_plain_name(p.simulation.name), "an accepted name is not a plain file name");
    fuzz::check(p.simulation.steps >= 0 && p.simulation.steps <= bounds::kMaxSteps, "steps out of bounds");
    fuzz::check(p.simulation.duration_s >= 0.0 && p.simulation.duration_s <= bounds::kMaxDuration_s,
                "duration out of bounds");
    fuzz::check(std::isfinite(p.concrete.young_pa) && p.concrete.young_pa <= bounds::kMaxModulus_pa,
                "modulus out of bounds");
    for (const WallParams& w : p.walls)
      fuzz::check(std::fabs(w.normal.norm() - 1.0) < 1e-12, "a wall normal is not a unit vector");
  } catch (const InputError& e) {
    fuzz::check_refusal(e);
  }
  return 0;
}
