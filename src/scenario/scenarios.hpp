// Scenario types (SPEC 5, 7): each builds a Simulation from its parameters and
// runs it. The command line only loads the scenario, picks the output folder
// and calls run_scenario.
#pragma once
#include <nlohmann/json.hpp>

#include "build/packing.hpp"
#include "core/simulation.hpp"
#include "io/scenario.hpp"
#include "scenario/run_loop.hpp"

namespace demcrete {

// Builds everything the run needs, reading every input file: throws
// InputError on bad input, before any output is written.
class PreparedRun {
 public:
  virtual ~PreparedRun() = default;
  // Runs and returns summary.json's content; writes series, VTK, final.csv, plots.
  virtual nlohmann::json run(const RunSettings& settings) = 0;
};

// The runner of the scenario's simulation.type (scenario/types.hpp).
std::unique_ptr<PreparedRun> prepare_run(const Scenario& scenario);

// The checks of prepare_run that need nothing built (no packing, no slab, no DE
// placed; a particle file is read and its rows checked): throws the InputError
// prepare_run would, else returns. `demcrete run --check`.
void check_run(const Scenario& scenario);

// Each type's prepare_X and check_X, listed by name in scenario/types.cpp.

// simulation.type = "free": DEs imported from CSV, walls, gravity, optional cohesive links.
std::unique_ptr<PreparedRun> prepare_free(const Scenario& scenario);
// simulation.type = "uniaxial" / "hydrostatic": the calibration tests (SPEC 5).
std::unique_ptr<PreparedRun> prepare_uniaxial(const Scenario& scenario);
std::unique_ptr<PreparedRun> prepare_hydrostatic(const Scenario& scenario);
// simulation.type = "tension": direct tension of the uniaxial cylinder through its
// clamped end layers (the tensile strength of the local law's concrete).
std::unique_ptr<PreparedRun> prepare_tension(const Scenario& scenario);

// simulation.type = "impact": the missile on the reinforced slab (SPEC 5, 6).
std::unique_ptr<PreparedRun> prepare_impact(const Scenario& scenario);

// The parts of check_run for one type, also run first by its prepare_*.
void check_free(const Scenario& scenario);     // the particle file's rows, or the FCC block
void check_impact(const Scenario& scenario);   // the slab's geometry, missile and rebar
void check_tension(const Scenario& scenario);  // clamped ends

// One line about a packing (size, solid fraction, built or cached), and its
// report for summary.json (solid fraction, contacts, radius histogram).
void print_packing(const Packing& packing);
nlohmann::json packing_report(const Packing& packing, const PackingParams& pp);

// Final DE state in the import format (SPEC 4).
void write_final_csv(const std::string& path, const Simulation& sim);

}  // namespace demcrete
