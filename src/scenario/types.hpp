// The table of scenario types (scenario/type_table.hpp) and the dispatch on it.
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace demcrete {

struct Scenario;
class PreparedRun;

struct ScenarioType {
  std::string name;  // simulation.type
  // Builds everything the run needs, reading every input file; throws InputError.
  std::unique_ptr<PreparedRun> (*prepare)(const Scenario&);
  // The checks of prepare that need nothing built (`run --check`); throws InputError.
  void (*check)(const Scenario&);
};

// Every type, in the table's order.
const std::vector<ScenarioType>& scenario_types();

}  // namespace demcrete
