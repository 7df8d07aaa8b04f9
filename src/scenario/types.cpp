// The table of scenario types (scenario/type_table.hpp) and the dispatch on it.
#include "scenario/types.hpp"

#include "core/error.hpp"
#include "scenario/scenarios.hpp"

namespace demcrete {

const std::vector<ScenarioType>& scenario_types() {
  static const std::vector<ScenarioType> types{
#define DEMCRETE_SCENARIO_TYPE(name, prepare, check) {#name, prepare, check},
#include "scenario/type_table.hpp"
#undef DEMCRETE_SCENARIO_TYPE
  };
  return types;
}

namespace {

// The schema admits only the table's names, so a miss is a defect of the program.
const ScenarioType& type_of(const Scenario& scenario) {
  const std::string& name = scenario.params.simulation.type;
  for (const ScenarioType& type : scenario_types())
    if (type.name == name) return type;
  throw InputError(scenario.file, 0, "internal: simulation.type \"" + name + "\" has no runner");
}

}  // namespace

void check_run(const Scenario& scenario) {
  const ScenarioType& type = type_of(scenario);
  if (type.check != nullptr) type.check(scenario);
}

std::unique_ptr<PreparedRun> prepare_run(const Scenario& scenario) { return type_of(scenario).prepare(scenario); }

}  // namespace demcrete
