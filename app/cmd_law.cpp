// demcrete law --history FILE.csv [--set KEY=VALUE]...  (SPEC 7, single-link driver)
//
// Plays a prescribed history of opening u = D - D_init, tangential displacement
// s and relative rotation theta (absolute values per row; the increments are
// the differences between rows, from a link at rest) on one link between two
// DEs, and prints u_m,F_n,F_s,M,state per row. The link frame is fixed: normal
// along x, the tangential displacement along y, the rotation about z; F_s and M
// are the components of the shear force and moment on the second DE along y and
// z. Each row is one step of laws/interaction_step.hpp, the engine's own update
// of an interaction (laws/link_driver.hpp): once the link is broken (tension
// rupture, steel rupture or loss of cohesion in shear) the pair becomes the
// engine's frictional contact (SPEC 3.4), touching where the link carried no
// force, min(r1 + r2, D_init - delta_p), with the concrete's compaction envelope
// when concrete.contact_hardening is on.
#include <CLI/CLI.hpp>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_status.hpp"
#include "core/error.hpp"
#include "core/params.hpp"
#include "io/input_bounds.hpp"
#include "io/history_csv.hpp"
#include "io/scenario.hpp"
#include "laws/link_driver.hpp"
#include "laws/link_state.hpp"

namespace demcrete::app {
namespace {

struct LawOptions {
  std::string history_file;
  std::vector<std::string> sets;
};

struct DriverSetup {
  ConcreteParams concrete;
  SteelParams steel;
  LinkDriverParams link;
  bool steel_link = false;  // link.material = "steel": SPEC 3.6 instead of 3.1-3.3
};

// ---- --set ---------------------------------------------------------------
// --set goes through the scenario loader's schema (same keys, types and ranges
// as a scenario file); link.material picks the law and is the driver's own key.
void apply_set(DriverSetup& setup, const std::string& assignment) {
  const auto equals = assignment.find('=');
  std::string key = equals == std::string::npos ? assignment : assignment.substr(0, equals);
  while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
  while (!key.empty() && std::isspace(static_cast<unsigned char>(key.front()))) key.erase(key.begin());
  if (key == "link.material" && equals != std::string::npos) {
    std::string value = assignment.substr(equals + 1);
    value.erase(0, value.find_first_not_of(" \t\""));
    value.erase(value.find_last_not_of(" \t\"") + 1);
    if (value == "concrete" || value == "steel") {
      setup.steel_link = value == "steel";
      return;
    }
    throw InputError("--set", 0, key + " = " + quote_input(value) + " is not a material; expected \"concrete\" or \"steel\"");
  }
  if (key.rfind("concrete.", 0) != 0 && key.rfind("steel.", 0) != 0 && key.rfind("link.", 0) != 0)
    throw InputError("--set", 0, "unknown key " + quote_input(key) + "; the law driver accepts concrete.*, steel.* (SPEC 3.8), "
                                 "link.r1_m, link.r2_m, link.d_init_m and link.material");
  Params params;
  params.concrete = setup.concrete;
  params.steel = setup.steel;
  params.link = setup.link;
  demcrete::apply_set(params, assignment);
  setup.concrete = params.concrete;
  setup.steel = params.steel;
  setup.link = params.link;
}

// ---- the driver ----------------------------------------------------------

double clean(double x) { return x + 0.0; }  // prints -0 as 0

// The whole table, or an InputError naming the row whose forces are not finite
// (nothing is printed then).
std::string play_history(const DriverSetup& setup, const std::vector<HistoryRow>& rows, const std::string& file) {
  LinkDriver driver(setup.concrete, setup.steel, setup.link.r1_m, setup.link.r2_m, setup.link.d_init_m,
                    setup.steel_link);
  std::string table = "u_m,F_n,F_s,M,state\n";
  for (const HistoryRow& row : rows) {
    const LinkDriver::Row out = driver.step_opening(row.opening, row.tangential, row.rotation);
    const double values[4] = {row.opening, out.normal_force, out.shear, out.moment};
    for (double v : values)
      if (!std::isfinite(v))
        throw InputError(file, row.line,
                         "this row gives a non-finite force or moment; expected a history within the "
                         "law's reach (smaller displacements, or stiffnesses within their bounds)");
    char text[160];
    std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g,%.17g,%s\n", clean(values[0]), clean(values[1]),
                  clean(values[2]), clean(values[3]), link_state_name(out.state));
    table += text;
  }
  return table;
}

int run_law(const LawOptions& options) {
  return with_exit_status([&]() -> int {
    DriverSetup setup;
    for (const std::string& assignment : options.sets) apply_set(setup, assignment);
    const auto rows = read_history_csv(options.history_file);  // all input checked before any output
    std::fputs(play_history(setup, rows, options.history_file).c_str(), stdout);
    std::fflush(stdout);
    return 0;
  });
}

}  // namespace

void add_law_command(CLI::App& app, int& status) {
  auto options = std::make_shared<LawOptions>();
  CLI::App* command = app.add_subcommand("law", "Play a prescribed u, s, theta history on one link (SPEC 7)");
  command->add_option("--history", options->history_file, "CSV with header u_m,s_m,theta_rad, one row per step")
      ->required();
  command
      ->add_option("--set", options->sets,
                   "KEY=VALUE: concrete.*, steel.*, link.r1_m, link.r2_m, link.d_init_m, link.material")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command->callback([options, &status] { status = run_law(*options); });
}

}  // namespace demcrete::app
