#include "scenario/run_session.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/core.h>
#include <limits>
#include <stdexcept>

#include "core/comm.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/vtk.hpp"
#include "scenario/interrupt.hpp"

namespace demcrete {

namespace fs = std::filesystem;

namespace {

// The first non-finite value of the state (DEs [begin, end), then walls, then
// bodies), in words, or "" when every value is finite.
std::string first_non_finite(const Simulation& sim, std::size_t begin, std::size_t end) {
  const auto finite = [](const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); };
  const auto shown = [](const Vec3& v) { return fmt::format("({:g}, {:g}, {:g})", v.x(), v.y(), v.z()); };
  const ParticleStore& P = sim.particles;
  for (std::size_t i = begin; i < end; ++i) {
    if (!finite(P.position[i])) return fmt::format("DE {} position {} m", i, shown(P.position[i]));
    if (!finite(P.velocity[i])) return fmt::format("DE {} velocity {} m/s", i, shown(P.velocity[i]));
    if (!finite(P.angular_velocity[i]))
      return fmt::format("DE {} angular velocity {} rad/s", i, shown(P.angular_velocity[i]));
  }
  for (std::size_t w = 0; w < sim.walls.size(); ++w)
    if (!finite(sim.walls[w].point) || !finite(sim.walls[w].force))
      return fmt::format("wall {} force {} N", w, shown(sim.walls[w].force));
  for (std::size_t b = 0; b < sim.bodies.size(); ++b) {
    const RigidBody& body = sim.bodies[b];
    if (!finite(body.position) || !finite(body.velocity) || !finite(body.angular_velocity))
      return fmt::format("body {} velocity {} m/s", b, shown(body.velocity));
  }
  if (!std::isfinite(sim.kinetic_energy())) return "kinetic energy not finite";
  return "";
}

// The same over the whole state. Read at samples only: it changes no bit of a
// run, and costs one pass over the DEs per series row. On several ranks each
// reads its own DEs; when one finds a value that is not finite, every rank reads
// every DE (after a copy), so that all stop at the same point with the same words.
std::string non_finite_state(Simulation& sim) {
  const auto [begin, end] = sim.own_des();
  std::string found = first_non_finite(sim, begin, end);
  if (comm::ranks() > 1 && comm::max_over_ranks(found.empty() ? 0 : 1) != 0) {
    sim.share_des();
    found = first_non_finite(sim, 0, sim.particles.size());
  }
  return found;
}

// For the tests (DEMCRETE_TEST_NAN_AT_STEP=N; docs/reliability.md): after step N
// the last DE's velocity turns NaN on the rank that steps it, as a diverging run's
// would, so that a test can follow a divergence that one rank alone finds.
// Nothing happens without the variable.
void test_nan(Simulation& sim) {
  static const std::int64_t at = [] {
    const char* v = std::getenv("DEMCRETE_TEST_NAN_AT_STEP");
    return v ? std::atoll(v) : std::int64_t{-1};
  }();
  if (sim.step_count != at || sim.particles.size() == 0) return;
  const std::size_t last = sim.particles.size() - 1;
  const auto [begin, end] = sim.own_des();
  if (last >= begin && last < end) sim.particles.velocity[last].y() = std::numeric_limits<double>::quiet_NaN();
}

std::string format_duration(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

// Opens series.csv: new with its header, or, continuing from a checkpoint, cut
// back to the rows the checkpoint had (a killed run may have written more).
std::ofstream open_series(const fs::path& file, const LoopControl& control, const RunRecord* restart) {
  if (restart) {
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec || size < static_cast<std::uintmax_t>(restart->series_bytes))
      throw CheckpointError(file.string(), fmt::format("has fewer bytes than the checkpoint's {} rows ({} bytes); "
                                                       "it is not this run's series", restart->series_rows,
                                                       restart->series_bytes));
    fs::resize_file(file, static_cast<std::uintmax_t>(restart->series_bytes));
    std::ofstream series(file, std::ios::app);
    if (!series) throw std::runtime_error("cannot write " + file.string());
    return series;
  }
  std::ofstream series(file);
  if (!series) throw std::runtime_error("cannot write " + file.string());
  for (std::size_t c = 0; c < control.columns.size(); ++c) series << (c ? "," : "") << control.columns[c].header;
  series << "\n";
  return series;
}

// Every file whole, then renamed: a run killed at any moment leaves each one valid.
template <class Write>
void atomically(const fs::path& file, Write&& write) {
  write_file_atomically(file.string(), [&](const std::string& temporary) { write(temporary); });
}

}  // namespace

// The progress shown while a run goes: a line redrawn on a terminal, or off one
// (a pipe, a batch job) a record every 5 % of the steps or 30 s.
class RunSession::Progress {
 public:
  Progress(const RunSettings& settings, std::int64_t steps, std::int64_t first_step)
      : settings_(settings), steps_(steps), first_step_(first_step), start_(omp_get_wtime()), last_(start_) {}
  // A run continued from a checkpoint starts its records at the next multiple of 5 %.
  void start_at(std::int64_t s) {
    while (s >= next_percent_step()) percent_ += 5;
  }

  void after_step(const Simulation& sim, std::int64_t s) {
    if (!settings_.progress && !settings_.progress_records) return;
    const double now = omp_get_wtime();
    const auto rate = [&] { return (sim.step_count - first_step_) / std::max(now - start_, 1e-9); };
    if (settings_.progress && now - last_ > 0.5) {
      last_ = now;
      std::fprintf(stderr, "\r  t = %.4e s  step %lld/%lld  %.3g DE-steps/s  ETA %s   ", sim.time,
                   static_cast<long long>(s), static_cast<long long>(steps_),
                   rate() * static_cast<double>(sim.particles.size()), format_duration((steps_ - s) / rate()).c_str());
      std::fflush(stderr);
    } else if (settings_.progress_records && (s >= next_percent_step() || now - last_ >= 30.0) && s < steps_) {
      last_ = now;
      start_at(s);
      std::fprintf(stderr, "progress: %.0f %%, step %lld/%lld, t = %.6g s, %s elapsed, ETA %s\n",
                   100.0 * static_cast<double>(s) / static_cast<double>(steps_), static_cast<long long>(s),
                   static_cast<long long>(steps_), sim.time, format_duration(now - start_).c_str(),
                   format_duration((steps_ - s) / rate()).c_str());
      std::fflush(stderr);
    }
  }
  void finish() const {
    if (settings_.progress) std::fprintf(stderr, "\r%100s\r", "");
  }

 private:
  std::int64_t next_percent_step() const { return (steps_ * (percent_ + 5) + 99) / 100; }

  const RunSettings& settings_;
  std::int64_t steps_, first_step_;
  double start_, last_;
  std::int64_t percent_ = 0;  // the last multiple of 5 % reported
};

RunSession::RunSession(Simulation& sim, LoopControl control, RunSettings settings)
    : sim_(sim), control_(std::move(control)), settings_(std::move(settings)) {
  const fs::path out(settings_.out_dir);
  // A rank that writes no files still takes part in each snapshot (several MPI
  // ranks: every rank writes its piece, or takes part in the copy of the state,
  // at the same steps); rank 0 makes the folder.
  const bool writes_vtk = control_.vtk_every > 0 && settings_.write_files;
  record_.source = settings_.source;
  const bool restart = !settings_.restart_from.empty();
  if (restart) {
    read_checkpoint(settings_.restart_from, sim_, record_, KeptInteractions::ByShare);
    if (control_.restore_state) control_.restore_state(record_.scenario_state);
    result_.max_abs_balance_error = record_.max_abs_balance_error;
    result_.final_balance_error = record_.final_balance_error;
    remove_stale_temporaries(out.string());
    if (settings_.write_files) remove_unlisted_checkpoint_pieces(out.string());
    if (writes_vtk) remove_stale_temporaries((out / "vtk").string());
  } else {
    record_.loop_first_step = sim_.step_count;
  }
  series_ = open_series(out / "series.csv", control_, restart && settings_.write_files ? &record_ : nullptr);
  if (writes_vtk) fs::create_directories(out / "vtk");

  const double start = omp_get_wtime();
  last_checkpoint_ = start;
  if (!restart) {
    sample();
    if (control_.vtk_every > 0) snapshot();
    stop_if_diverged();
  }
  first_step_ = sim_.step_count;
  progress_ = std::make_unique<Progress>(settings_, control_.steps, first_step_);
  progress_->start_at(sim_.step_count - record_.loop_first_step);
  done_ = sim_.step_count - record_.loop_first_step >= control_.steps;
  if (done_) progress_->finish();
  wall_s_ += omp_get_wtime() - start;
}

RunSession::~RunSession() = default;

std::int64_t RunSession::steps_left() const {
  return done_ ? 0 : control_.steps - (sim_.step_count - record_.loop_first_step);
}

void RunSession::stop_if_diverged() {
  if (diverged_.empty()) return;
  done_ = true;
  if (settings_.progress) std::fprintf(stderr, "\r%100s\r", "");
  throw DivergedError(fmt::format("step {}, t = {:.6g} s: {}; the files written so far are kept in {}",
                                  sim_.step_count, sim_.time, diverged_, settings_.out_dir));
}

void RunSession::sample() {
  ScopedPhase timer(sim_.timers, Phase::Output);
  // On several ranks nothing is copied for a row: what the columns read is the
  // same on every rank (the energies' block sums, the walls, the bodies), or
  // counted per rank and summed (the link statistics), or shared after every
  // step (the DEs of a scenario whose hooks read them).
  char cell[32];
  last_row_.resize(control_.columns.size());
  for (std::size_t c = 0; c < control_.columns.size(); ++c) {
    last_row_[c] = control_.columns[c].value(sim_);
    std::snprintf(cell, sizeof cell, "%.9g", last_row_[c]);
    series_ << (c ? "," : "") << cell;
  }
  series_ << "\n";
  series_.flush();  // a long run's series can be followed while it runs
  ++record_.series_rows;
  const double error = sim_.energy_snapshot().balance_error();
  result_.max_abs_balance_error = std::max(result_.max_abs_balance_error, std::fabs(error));
  result_.final_balance_error = error;
  diverged_ = non_finite_state(sim_);
}

void RunSession::snapshot() {
  ScopedPhase timer(sim_.timers, Phase::Output);
  const std::string stem = fmt::format("{:08d}", sim_.step_count);
  const fs::path dir = fs::path(settings_.out_dir) / "vtk";
  std::string particles_file = "particles_" + stem + ".vtu", links_file = "links_" + stem + ".vtu";
  if (sim_.stepping_in_shares()) {
    write_snapshot_pieces(stem);
    if (!settings_.write_files) return;
    particles_file = "particles_" + stem + ".pvtu";
    links_file = "links_" + stem + ".pvtu";
  } else {
    // One rank, or several after a restart before the first step (every rank
    // holds everything): one file of each, written by rank 0.
    if (!settings_.write_files) return;  // another rank writes it
    std::vector<VtkField> extra;
    if (control_.particle_fields) extra = control_.particle_fields(sim_);
    atomically(dir / particles_file, [&](const std::string& f) { write_particles_vtu(f, sim_, extra); });
    atomically(dir / links_file, [&](const std::string& f) { write_links_vtu(f, sim_); });
  }
  record_.particle_snapshots.push_back({sim_.time, particles_file, 0});
  record_.link_snapshots.push_back({sim_.time, links_file, 0});
  atomically(dir / "particles.pvd", [&](const std::string& f) { write_pvd(f, record_.particle_snapshots); });
  atomically(dir / "links.pvd", [&](const std::string& f) { write_pvd(f, record_.link_snapshots); });
  // Rigid bodies (the missile): one surface per body, parts of one .pvd.
  for (std::size_t b = 0; b < sim_.bodies.size(); ++b) {
    const std::string file = fmt::format("body{}_{}.vtu", b, stem);
    atomically(dir / file, [&](const std::string& f) { write_body_vtu(f, sim_.bodies[b]); });
    record_.body_snapshots.push_back({sim_.time, file, static_cast<int>(b)});
  }
  if (!sim_.bodies.empty())
    atomically(dir / "bodies.pvd", [&](const std::string& f) { write_pvd(f, record_.body_snapshots); });
}

namespace {

// After each rank has written its piece of a file (failure: what went wrong
// here, or empty): every rank learns whether every piece was written, and all
// stop if one was not (rank 0 would list a piece that is not there).
void stop_unless_every_rank_wrote(std::string failure, const std::string& piece) {
  if (comm::max_over_ranks(failure.empty() ? 0 : 1) == 0) return;
  if (failure.empty()) failure = piece + " could not be written on another MPI rank";
  throw std::runtime_error(failure);
}

}  // namespace

void RunSession::write_snapshot_pieces(const std::string& stem) {
  // Each rank its own DEs and the links of its own interactions, in the run's
  // folder, as particles_STEM_R.vtu and links_STEM_R.vtu (R its rank); once
  // every piece is whole, rank 0 lists them in a .pvtu of each. Nothing is
  // copied between the ranks: each holds what its pieces read up to date
  // (Simulation::stepping_in_shares), the damage of its DEs included (their
  // links are its own interactions or its ghosts).
  const fs::path dir = fs::path(settings_.run_dir.empty() ? settings_.out_dir : settings_.run_dir) / "vtk";
  const auto piece = [&](const char* kind, int r) { return fmt::format("{}_{}_{}.vtu", kind, stem, r); };
  const auto [de_begin, de_end] = sim_.own_des();
  const auto [k_begin, k_end] = sim_.own_interactions();
  VtkLayout particles_layout, links_layout;
  std::string failure;
  try {
    std::vector<VtkField> extra;
    if (control_.particle_fields) extra = control_.particle_fields(sim_);
    atomically(dir / piece("particles", comm::rank()), [&](const std::string& f) {
      particles_layout = write_particles_vtu(f, sim_, extra, de_begin, de_end);
    });
    atomically(dir / piece("links", comm::rank()),
               [&](const std::string& f) { links_layout = write_links_piece_vtu(f, sim_, k_begin, k_end); });
  } catch (const std::exception& e) {
    failure = e.what();
  }
  stop_unless_every_rank_wrote(failure, "a VTK piece of step " + stem);
  if (!settings_.write_files) return;
  std::vector<std::string> particle_pieces, link_pieces;
  for (int r = 0; r < comm::ranks(); ++r) {
    particle_pieces.push_back(piece("particles", r));
    link_pieces.push_back(piece("links", r));
  }
  atomically(dir / ("particles_" + stem + ".pvtu"),
             [&](const std::string& f) { write_pvtu(f, particle_pieces, particles_layout); });
  atomically(dir / ("links_" + stem + ".pvtu"), [&](const std::string& f) { write_pvtu(f, link_pieces, links_layout); });
}

void RunSession::checkpoint() {
  ScopedPhase timer(sim_.timers, Phase::Output);
  const std::int64_t index = record_.checkpoints_written++;  // (on every rank: the same names)
  // On several ranks stepping their shares, each writes its own DEs and
  // interactions in a piece, which it holds up to date, and rank 0 the rest,
  // which every rank holds alike: nothing is copied. Otherwise rank 0 writes the
  // whole state.
  std::vector<CheckpointPiece> pieces;
  if (sim_.stepping_in_shares()) pieces = write_checkpoint_pieces(index);
  if (!settings_.write_files) {
    last_checkpoint_ = omp_get_wtime();
    return;
  }
  const fs::path out(settings_.out_dir);
  series_.flush();
  record_.series_bytes = static_cast<std::int64_t>(fs::file_size(out / "series.csv"));
  record_.max_abs_balance_error = result_.max_abs_balance_error;
  record_.final_balance_error = result_.final_balance_error;
  record_.scenario_state.clear();
  if (control_.save_state) control_.save_state(record_.scenario_state);
  result_.checkpoint = (out / checkpoint_name(index)).string();
  write_checkpoint(result_.checkpoint, sim_, record_, pieces);
  remove_stale_checkpoint_pieces(out.string(), index, pieces);
  last_checkpoint_ = omp_get_wtime();
}

std::vector<CheckpointPiece> RunSession::write_checkpoint_pieces(std::int64_t index) {
  // Into the run's folder (rank 0's), each rank's own DEs and interactions, named
  // by step and rank; then, every piece written, every rank learns each piece's
  // rows and checksum, which rank 0's main file lists.
  const fs::path dir(settings_.run_dir.empty() ? settings_.out_dir : settings_.run_dir);
  const int rank = comm::rank(), ranks = comm::ranks();
  CheckpointPiece own;
  std::string failure;
  try {
    own = write_checkpoint_piece((dir / checkpoint_piece_name(index, sim_.step_count, rank, ranks)).string(), sim_,
                                 sim_.own_des(), sim_.own_interactions(), rank, ranks);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  stop_unless_every_rank_wrote(failure, "a checkpoint piece");
  // (A sum of each rank's own entries, the others 0: every rank gets all.)
  std::vector<unsigned long long> listed(3 * static_cast<std::size_t>(ranks), 0);
  listed[3 * rank] = static_cast<unsigned long long>(own.des);
  listed[3 * rank + 1] = static_cast<unsigned long long>(own.interactions);
  listed[3 * rank + 2] = own.checksum;
  comm::sum_over_ranks(listed);
  std::vector<CheckpointPiece> pieces;
  for (int r = 0; r < ranks; ++r)
    pieces.push_back({checkpoint_piece_name(index, sim_.step_count, r, ranks), static_cast<std::int64_t>(listed[3 * r]),
                      static_cast<std::int64_t>(listed[3 * r + 1]), static_cast<std::uint64_t>(listed[3 * r + 2])});
  return pieces;
}

std::string RunSession::checkpoint_now() {
  checkpoint();
  return result_.checkpoint;
}

std::int64_t RunSession::advance(std::int64_t steps) {
  if (done_ || steps <= 0) return 0;
  const double start = omp_get_wtime();
  const bool vtk = control_.vtk_every > 0;
  const SimulationParams& sp = sim_.params.simulation;
  const std::int64_t before = sim_.step_count;
  const std::int64_t first = sim_.step_count - record_.loop_first_step + 1;
  const std::int64_t end = std::min(control_.steps, first - 1 + steps);
  for (std::int64_t s = first; s <= end; ++s) {
    try {
      sim_.step();
      test_nan(sim_);
    } catch (const DivergedError& e) {  // a step that cannot go on (no cell for a NaN position)
      sample();
      if (diverged_.empty()) diverged_ = e.what();
      stop_if_diverged();
    }
    const bool last = s == control_.steps;
    bool stop = false;
    if (control_.hooks_read_des) sim_.share_des();
    if (control_.observe) control_.observe(sim_);
    if (control_.stop) stop = control_.stop(sim_, result_.stop_reason);
    if (s % control_.series_every == 0 || last || stop) sample();
    if (vtk && (s % control_.vtk_every == 0 || last || stop)) snapshot();
    stop_if_diverged();  // before any checkpoint: a checkpoint never holds a diverged state
    // A checkpoint after a whole step (none after the last: the run is complete).
    const int signal_here = interrupt_signal();  // read once: a signal may come at any moment
    const bool due_here = signal_here != 0 ||
                          (sp.checkpoint_every_steps > 0 && s % sp.checkpoint_every_steps == 0) ||
                          (sp.checkpoint_every_s > 0.0 && omp_get_wtime() - last_checkpoint_ >= sp.checkpoint_every_s);
    // On several ranks every rank checkpoints and stops after the same step: one
    // reduction of 2 x signal + due (a signal makes a checkpoint due, so the
    // largest value carries the largest signal, and the due bit of any rank).
    const int agreed = comm::max_over_ranks(2 * signal_here + (due_here ? 1 : 0));
    const int signal = agreed / 2;
    if (signal != 0) note_interrupt(signal);
    const bool due = signal != 0 || (agreed & 1) != 0;
    if (due && !last && !stop) checkpoint();
    if (signal != 0 && !last && !stop) {
      result_.interrupted_by = signal;
      result_.stop_reason = fmt::format("interrupted by {} after step {}", signal_name(signal), sim_.step_count);
      done_ = true;
      break;
    }
    progress_->after_step(sim_, s);
    if (stop || last) {
      done_ = true;
      break;
    }
  }
  if (done_) progress_->finish();
  wall_s_ += omp_get_wtime() - start;
  return sim_.step_count - before;
}

LoopResult RunSession::result() {
  series_.flush();
  LoopResult r = result_;
  r.steps = sim_.step_count - record_.loop_first_step;
  r.session_steps = sim_.step_count - first_step_;
  r.wall_s = wall_s_;
  return r;
}

}  // namespace demcrete
