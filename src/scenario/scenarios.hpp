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

class RunSession;

// Builds everything the run needs, reading every input file: throws
// InputError on bad input, before any output is written.
//
// A run is begun, advanced and finished; run() does the three in a row, as
// `demcrete run` does, and a caller stepping it itself (the Python module)
// computes the same bits, since the loop is the same RunSession either way.
class PreparedRun {
 public:
  PreparedRun();
  virtual ~PreparedRun();
  // Runs to the end and returns summary.json's content; writes series, VTK, final.csv.
  nlohmann::json run(const RunSettings& settings);

  // Initialises the simulation, opens series.csv and vtk/ in settings.out_dir and
  // samples t = 0 (or continues from settings.restart_from). Once only.
  void begin(const RunSettings& settings);
  bool begun() const { return session_ != nullptr; }
  // Up to `steps` more steps of the loop (fewer at its end); returns how many ran.
  std::int64_t advance(std::int64_t steps);
  // The loop has ended (its last step, an early stop, a signal): advance does nothing.
  bool done() const;
  const RunSession& session() const { return *session_; }
  // A checkpoint of the state now (RunSession::checkpoint_now); returns its path.
  std::string checkpoint();
  // The end-of-run outputs for the current state (final.csv and the type's own
  // files) into `out_dir`, and summary.json's content. May be called again after
  // more steps: it changes nothing the loop goes on with.
  nlohmann::json finish(const std::string& out_dir);

  virtual Simulation& simulation() = 0;
  const RunSettings& settings() const { return settings_; }

 protected:
  // The type's loop (columns, stop test, observers) for the initialised
  // simulation; `settings` is the run's (it lives as long as the run).
  virtual LoopControl start(const RunSettings& settings) = 0;
  // The type's end-of-run outputs into `out` and its summary, after `loop`.
  virtual nlohmann::json conclude(const LoopResult& loop, const std::string& out) = 0;

 private:
  RunSettings settings_;
  std::unique_ptr<RunSession> session_;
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
// simulation.type = "oedometric": the hydrostatic cube with its lateral faces held.
std::unique_ptr<PreparedRun> prepare_oedometric(const Scenario& scenario);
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
