// The time loop shared by every scenario: sampling of series columns, VTK
// snapshots, the progress line, and the end-of-run performance table.
#pragma once
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/simulation.hpp"
#include "io/checkpoint.hpp"

namespace demcrete {

struct RunSettings {
  std::string out_dir;    // existing, empty folder (a restart: the run's own folder)
  bool quiet = false;     // no progress line, no end-of-run table
  bool progress = false;  // a progress line on the terminal
  bool progress_records = false;  // off a terminal: a progress record every 5 % or 30 s
  ScenarioSource source;     // recorded in the checkpoints
  std::string restart_from;  // a checkpoint to continue from (empty: from t = 0)
  // false on the MPI ranks other than 0 (docs/parallel.md): the same steps, but of
  // the VTK snapshots and checkpoints only their pieces, and series.csv in their
  // own scratch folder.
  bool write_files = true;
  // The run's folder on every rank (rank 0's; empty: out_dir): where each rank
  // writes its piece of a VTK snapshot or checkpoint when the ranks step their shares.
  std::string run_dir;
};

// One column of series.csv: the header names the quantity and its unit.
struct SeriesColumn {
  std::string header;
  std::function<double(const Simulation&)> value;
};

// The columns every run has: time, step, energies and the balance error.
std::vector<SeriesColumn> standard_series_columns();
// Fractions of the initial concrete cohesive links per state (SPEC 3.1, 6).
// The statistics are computed once per sample; `on_sample`, when given, receives them.
struct LinkStatistics;
using LinkSampleHook = std::function<void(const Simulation&, const LinkStatistics&)>;
std::vector<SeriesColumn> link_series_columns(LinkSampleHook on_sample = {});

struct LoopControl {
  std::int64_t steps = 0;           // total steps to run
  std::int64_t series_every = 1;    // steps between series rows
  std::int64_t vtk_every = 0;       // steps between VTK snapshots (<= 0: none)
  std::vector<SeriesColumn> columns;
  // Called after each step; returns true to stop early (and says why in `reason`).
  // May also change the loading (wall velocities) between phases.
  std::function<bool(Simulation&, std::string& reason)> stop;
  // Called after each step, before the stop test (e.g. to write sections at given times).
  std::function<void(const Simulation&)> observe;
  // observe or stop reads DEs (positions, forces) after every step: on several MPI
  // ranks, every rank's are then copied to every rank first (Simulation::share_des).
  bool hooks_read_des = false;
  // Extra per-DE fields for the VTK snapshots (e.g. damage).
  std::function<std::vector<struct VtkField>(const Simulation&)> particle_fields;
  // The scenario's own run state (what observe and stop accumulate), by name,
  // for the checkpoints: saved after a step, restored before the next one.
  std::function<void(std::map<std::string, std::vector<double>>&)> save_state;
  std::function<void(const std::map<std::string, std::vector<double>>&)> restore_state;
};

struct LoopResult {
  std::int64_t steps = 0;          // since the run began (across restarts)
  std::int64_t session_steps = 0;  // by this process, in wall_s
  double wall_s = 0.0;
  double max_abs_balance_error = 0.0;
  double final_balance_error = 0.0;
  std::string stop_reason;  // empty when all steps ran
  int interrupted_by = 0;   // the signal (SIGINT, SIGTERM) that stopped it, or 0
  std::string checkpoint;   // the last checkpoint written, if any
};

// A loop of `steps` steps (overridden by simulation.steps or duration_s when
// given) with simulation.series_every / vtk_every, or by default about
// `rows` series rows and `snapshots` VTK snapshots (vtk_every < 0: none).
LoopControl loop_control(const SimulationParams& p, double dt, std::int64_t steps, std::int64_t rows,
                         std::int64_t snapshots);

// Appends the energy columns (all but t_s), the link-state fractions and the DE
// damage field of a run with cohesive links.
void add_standard_outputs(LoopControl& control, bool with_links, LinkSampleHook on_sample = {});

// Runs the loop, writing series.csv, vtk/ and the .pvd index into settings.out_dir,
// and checkpoints there (simulation.checkpoint_every_s / _steps, and on SIGINT or
// SIGTERM, which stop it after the step). With settings.restart_from, continues
// from that checkpoint: the same rows, snapshots and bits as a run never stopped.
LoopResult run_loop(Simulation& sim, const LoopControl& control, const RunSettings& settings);

// Keys every summary.json has (SPEC 7), from the simulation and the loop.
nlohmann::json standard_summary(const Simulation& sim, const LoopResult& loop, const std::string& scenario_name,
                                const std::string& type);

// The end-of-run performance line and phase table (LAMMPS style).
std::string performance_report(const Simulation& sim, const LoopResult& loop);

// Steps from simulation.steps or simulation.duration_s.
std::int64_t steps_for(const SimulationParams& p, double dt);

}  // namespace demcrete
