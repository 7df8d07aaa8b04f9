#include "laws/law_history.hpp"

#include <cctype>
#include <cmath>

#include "core/error.hpp"
#include "io/scenario.hpp"
#include "laws/link_driver.hpp"

namespace demcrete {

void LawHistorySetup::apply(const std::string& assignment) {
  const auto equals = assignment.find('=');
  std::string key = equals == std::string::npos ? assignment : assignment.substr(0, equals);
  while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
  while (!key.empty() && std::isspace(static_cast<unsigned char>(key.front()))) key.erase(key.begin());
  if (key == "link.material" && equals != std::string::npos) {
    std::string value = assignment.substr(equals + 1);
    value.erase(0, value.find_first_not_of(" \t\""));
    value.erase(value.find_last_not_of(" \t\"") + 1);
    if (value == "concrete" || value == "steel") {
      steel_link = value == "steel";
      return;
    }
    throw InputError("--set", 0, key + " = " + quote_input(value) + " is not a material; expected \"concrete\" or \"steel\"",
                     key);
  }
  if (key.rfind("concrete.", 0) != 0 && key.rfind("steel.", 0) != 0 && key.rfind("link.", 0) != 0)
    throw InputError("--set", 0, "unknown key " + quote_input(key) + "; the law driver accepts concrete.*, steel.* (SPEC 3.8), "
                                 "link.r1_m, link.r2_m, link.d_init_m and link.material",
                     key);
  Params params;
  params.concrete = concrete;
  params.steel = steel;
  params.link = link;
  apply_set(params, assignment);
  concrete = params.concrete;
  steel = params.steel;
  link = params.link;
}

std::vector<LawHistoryRow> play_law_history(const LawHistorySetup& setup, const std::vector<HistoryRow>& rows,
                                            const std::string& file) {
  LinkDriver driver(setup.concrete, setup.steel, setup.link.r1_m, setup.link.r2_m, setup.link.d_init_m,
                    setup.steel_link);
  std::vector<LawHistoryRow> table;
  table.reserve(rows.size());
  for (const HistoryRow& row : rows) {
    const LinkDriver::Row out = driver.step_opening(row.opening, row.tangential, row.rotation);
    const LawHistoryRow result{row.opening, out.normal_force, out.shear, out.moment, out.state};
    for (double v : {result.opening, result.normal_force, result.shear, result.moment})
      if (!std::isfinite(v))
        throw InputError(file, row.line,
                         "this row gives a non-finite force or moment; expected a history within the "
                         "law's reach (smaller displacements, or stiffnesses within their bounds)");
    table.push_back(result);
  }
  return table;
}

}  // namespace demcrete
