// The time loop of a run as an object that is stepped (SPEC 7, 9): built, it
// opens series.csv and vtk/ and samples t = 0 (or continues from a checkpoint);
// advance(n) runs up to n more steps with the loop's samples, snapshots and
// checkpoints; result() reports the loop so far. run_loop (run_loop.hpp) is one
// session advanced to its end, so a run stepped in parts (the Python module)
// computes the same bits as one run whole.
#pragma once
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>

#include "io/checkpoint.hpp"
#include "scenario/run_loop.hpp"

namespace demcrete {

class RunSession {
 public:
  // `control` and `settings` are kept (copied); `sim` must outlive the session.
  RunSession(Simulation& sim, LoopControl control, RunSettings settings);
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  // Runs up to `steps` more steps (fewer when the loop ends: its last step, an
  // early stop, a signal) and returns how many ran. Throws DivergedError when the
  // state becomes non-finite; the session is done then.
  std::int64_t advance(std::int64_t steps);
  // No step left: the loop's last step ran, it stopped early, diverged or was interrupted.
  bool done() const { return done_; }
  // Steps of the loop still to run when nothing stops it early.
  std::int64_t steps_left() const;
  const LoopControl& control() const { return control_; }
  // The values of the last row this session wrote to series.csv (the columns of
  // control().columns, unrounded); empty before its first row.
  const std::vector<double>& last_series_row() const { return last_row_; }
  // Wall time (s) of the session's own work so far (its steps, samples,
  // snapshots, checkpoints): summary.json's wall_s.
  double wall_s() const { return wall_s_; }
  // The loop so far (series.csv flushed): what run_loop returns at its end.
  LoopResult result();
  // Writes a checkpoint of the state after the last step, as the loop writes them
  // (the next of checkpoint-0.h5 / -1.h5 in the run's folder), and returns its path:
  // `demcrete run --restart` continues from it to the same bits.
  std::string checkpoint_now();

 private:
  void sample();
  void snapshot();
  // On several ranks stepping their shares: this rank's pieces of the snapshot,
  // and on rank 0 the .pvtu files listing every rank's.
  void write_snapshot_pieces(const std::string& stem);
  void checkpoint();
  // On several ranks stepping their shares: each rank writes its piece of the
  // checkpoint; returns them all (on every rank).
  std::vector<CheckpointPiece> write_checkpoint_pieces(std::int64_t index);
  void stop_if_diverged();

  class Progress;
  Simulation& sim_;
  LoopControl control_;
  RunSettings settings_;
  LoopResult result_;
  RunRecord record_;
  std::ofstream series_;
  std::string diverged_;  // set by a sample that finds a non-finite state
  std::vector<double> last_row_;
  std::unique_ptr<Progress> progress_;
  std::int64_t first_step_ = 0;   // the simulation's step count when this session began
  double wall_s_ = 0.0;           // wall time spent in the session's own work
  double last_checkpoint_ = 0.0;  // omp_get_wtime() of the last checkpoint (or the start)
  bool done_ = false;
};

}  // namespace demcrete
