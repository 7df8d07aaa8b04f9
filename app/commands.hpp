// Each subcommand registers itself on the CLI11 app; its callback stores the
// process exit status (app/exit_status.hpp) in `status`.
#pragma once
namespace CLI { class App; }

namespace demcrete::app {

void add_run_command(CLI::App& app, int& status);      // demcrete run (cmd_run.cpp)
void add_law_command(CLI::App& app, int& status);      // demcrete law (cmd_law.cpp)
void add_formula_command(CLI::App& app, int& status);  // demcrete formula (cmd_formula.cpp)
void add_sweep_command(CLI::App& app, int& status);    // demcrete sweep (cmd_sweep.cpp)
void add_ballistic_command(CLI::App& app, int& status);  // demcrete ballistic-limit (cmd_ballistic.cpp)

}  // namespace demcrete::app
