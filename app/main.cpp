// demcrete: the command line, thin over the engine library (SPEC 7).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"demcrete: discrete element model of reinforced concrete under missile impact"};
  app.require_subcommand(1);
  int status = 0;
  demcrete::app::add_run_command(app, status);
  demcrete::app::add_law_command(app, status);
  demcrete::app::add_formula_command(app, status);
  demcrete::app::add_sweep_command(app, status);
  demcrete::app::add_ballistic_command(app, status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // A bad command line is bad input: one line, exit status 2.
    std::fprintf(stderr, "error: command line:0: %s (see demcrete --help)\n", e.what());
    return 2;
  }
  return status;
}
