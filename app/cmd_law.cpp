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
#include "laws/law_history.hpp"
#include "laws/link_state.hpp"

namespace demcrete::app {
namespace {

struct LawOptions {
  std::string history_file;
  std::vector<std::string> sets;
};

// ---- the driver ----------------------------------------------------------

double clean(double x) { return x + 0.0; }  // prints -0 as 0

// The whole table, or an InputError naming the row whose forces are not finite
// (nothing is printed then).
std::string play_history(const LawHistorySetup& setup, const std::vector<HistoryRow>& rows, const std::string& file) {
  std::string table = "u_m,F_n,F_s,M,state\n";
  for (const LawHistoryRow& row : play_law_history(setup, rows, file)) {
    char text[160];
    std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g,%.17g,%s\n", clean(row.opening), clean(row.normal_force),
                  clean(row.shear), clean(row.moment), link_state_name(row.state));
    table += text;
  }
  return table;
}

int run_law(const LawOptions& options) {
  return with_exit_status([&]() -> int {
    LawHistorySetup setup;
    for (const std::string& assignment : options.sets) setup.apply(assignment);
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
