// demcrete: the command line, thin over the engine library (SPEC 7).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>

#include "commands.hpp"
#include "core/comm.hpp"

int main(int argc, char** argv) {
  // Under mpirun, one simulation on several ranks (docs/parallel.md): `run` only.
  demcrete::comm::start(argc, argv);
  if (demcrete::comm::ranks() > 1) {
    if (argc < 2 || std::strcmp(argv[1], "run") != 0) {
      if (demcrete::comm::rank() == 0)
        std::fprintf(stderr, "error: command line:0: only `demcrete run` runs on several MPI ranks (%d here); "
                             "run the others without mpirun\n", demcrete::comm::ranks());
      demcrete::comm::finish(2);
    }
    // Rank 0 speaks for the run: the others' lines would be its own again.
    if (demcrete::comm::rank() != 0) {
      if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) demcrete::comm::finish(1);
    }
  }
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
    demcrete::comm::finish(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    demcrete::comm::finish(app.exit(e));
  } catch (const CLI::ParseError& e) {
    // A bad command line is bad input: one line, exit status 2.
    std::fprintf(stderr, "error: command line:0: %s (see demcrete --help)\n", e.what());
    demcrete::comm::finish(2);
  }
  demcrete::comm::finish(status);
}
