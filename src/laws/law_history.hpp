// A prescribed history played on one link (SPEC 7, `demcrete law` and the
// Python module's law_history): the driver's parameters from --set
// assignments, and the table of forces row by row.
#pragma once
#include <string>
#include <vector>

#include "core/params.hpp"
#include "io/history_csv.hpp"
#include "laws/link_state.hpp"

namespace demcrete {

struct LawHistorySetup {
  ConcreteParams concrete;
  SteelParams steel;
  LinkDriverParams link;
  bool steel_link = false;  // link.material = "steel": SPEC 3.6 instead of 3.1-3.3

  // One "KEY=VALUE" override through the scenario schema (same keys, types and
  // ranges as a scenario file): concrete.*, steel.*, link.*, and link.material,
  // the driver's own key. Throws InputError("--set", 0, ...).
  void apply(const std::string& assignment);
};

// One row of the result: the opening played and what the link gives
// (laws/link_driver.hpp).
struct LawHistoryRow {
  double opening, normal_force, shear, moment;
  LinkState state;
};

// Every row from a link at rest, or an InputError(file, row.line) naming the
// first row whose forces are not finite.
std::vector<LawHistoryRow> play_law_history(const LawHistorySetup& setup, const std::vector<HistoryRow>& rows,
                                            const std::string& file);

}  // namespace demcrete
