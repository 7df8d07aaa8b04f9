// Checkpoints (docs/reliability.md): the whole state a run's next step reads, and
// the state of the loop around it, in one HDF5 file, so that a run continued from
// it computes the same bits as the run that was never stopped. Versioned and
// checksummed: a file from another version, or damaged, is refused.
#pragma once
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/simulation.hpp"
#include "io/vtk.hpp"

namespace demcrete {

// The layouts' numbers: written to every file, and a file with another is refused.
// Format 1: one file holds the whole state. Format 2: the same but for the DEs
// and the interactions, which are in pieces, one file for each MPI rank (its own
// DEs and interactions, written by it), that the main file lists in rank order
// with their rows and checksums (docs/reliability.md).
inline constexpr std::int64_t kCheckpointFormat = 1;
inline constexpr std::int64_t kCheckpointPiecesFormat = 2;

// A checkpoint that cannot be used: the file and what is wrong (main prints
// "error: FILE: what is wrong" and exits 2).
class CheckpointError : public std::runtime_error {
 public:
  CheckpointError(std::string file, const std::string& message)
      : std::runtime_error(message), file_(std::move(file)) {}
  std::string formatted() const { return "error: " + file_ + ": " + what(); }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// Where the run came from: what `demcrete run --restart` rebuilds it from.
struct ScenarioSource {
  std::string text;          // the scenario's TOML, as read
  std::string file;          // the path as given, or "<embedded:NAME>"
  std::string directory;     // absolute: relative paths in the scenario resolve against it
  std::string default_name;  // simulation.name when the text has none
  std::vector<std::string> sets;  // the --set overrides, in order
};

// The loop's own state and the scenario's (run_loop, scenarios).
struct RunRecord {
  ScenarioSource source;
  std::int64_t step_count = 0;       // set when read: the simulation's step and time
  double time = 0.0;
  std::int64_t loop_first_step = 0;  // the step count when the loop began
  std::int64_t series_rows = 0;      // rows of series.csv (after its header)
  std::int64_t series_bytes = 0;     // its size in bytes, through the last row
  std::int64_t checkpoints_written = 0;
  double max_abs_balance_error = 0.0;
  double final_balance_error = 0.0;
  std::vector<PvdEntry> particle_snapshots, link_snapshots, body_snapshots;
  // The scenario's values accumulated while it runs (maxima, curves, phases), by name.
  std::map<std::string, std::vector<double>> scenario_state;
};

// One piece of a checkpoint (format 2), as its main file lists it.
struct CheckpointPiece {
  std::string file;                // its name, in the main file's folder
  std::int64_t des = 0;            // the DEs it holds
  std::int64_t interactions = 0;   // the interactions it holds
  std::uint64_t checksum = 0;      // the checksum it records
};

// Writes the checkpoint whole to a temporary beside `path`, syncs it, renames it.
// With `pieces` (format 2), the DEs and the interactions are those of the
// pieces, in order, written before and left out of this file.
void write_checkpoint(const std::string& path, const Simulation& sim, const RunRecord& record,
                      const std::vector<CheckpointPiece>& pieces = {});

// A piece: the DEs and the interactions in the [begin, end) given of sim's (a
// rank's own), at its step, written as write_checkpoint writes (temporary,
// sync, rename) to `path`, whose name is checkpoint_piece_name's.
CheckpointPiece write_checkpoint_piece(const std::string& path, const Simulation& sim,
                                       std::pair<std::size_t, std::size_t> des,
                                       std::pair<std::size_t, std::size_t> interactions, int rank, int ranks);

// "checkpoint-K.step-S.rank-R-of-N.h5", K alternating as checkpoint_name's: a
// name of its own for each step and rank count, so that the pieces of a new
// checkpoint never replace those the previous one of the same K lists (that
// one stays whole until the new main file replaces it).
std::string checkpoint_piece_name(std::int64_t index, std::int64_t step, int rank, int ranks);

// Once checkpoint K's main file is replaced: removes the pieces of K in `folder`
// that `keep` does not list (those of the checkpoint it replaced).
void remove_stale_checkpoint_pieces(const std::string& folder, std::int64_t index,
                                    const std::vector<CheckpointPiece>& keep);

// The same for both checkpoints, each keeping what its main file lists (at a
// restart: a run killed after a main file was replaced and before the pieces it
// no longer lists were removed leaves them). A main file that cannot be read
// keeps all the pieces of its K.
void remove_unlisted_checkpoint_pieces(const std::string& folder);

// Reads a checkpoint into `sim` (DEs, interactions, walls, bodies, their contacts,
// energies, neighbour-list state, step and time) and `record`, its pieces too
// (format 2: the whole store, whatever the rank count that wrote it). `sim` must hold the
// parameters of the scenario it came from (a rebuilt run): the file holds no
// parameter. Throws CheckpointError when the file is not one of this version's
// checkpoints or fails its checksum.
//
// What of the interactions the pieces hold `sim` keeps (each piece checked whole
// first): all; on several MPI ranks, with ByShare, those whose `first` is in
// this rank's first share (whole blocks of about as many DEs), which every rank
// reads at once, then the shares set as at a build (the ghosts fetched): no rank
// holds the whole store; or none (a check). A checkpoint of one file (written by
// one rank) is kept whole.
enum class KeptInteractions { All, ByShare, None };
void read_checkpoint(const std::string& path, Simulation& sim, RunRecord& record,
                     KeptInteractions kept = KeptInteractions::All);

// Checks a checkpoint whole (format, version, checksums, its pieces) and returns
// its record, holding one piece's interactions at a time.
RunRecord inspect_checkpoint(const std::string& path);

// The newest valid checkpoint-*.h5 in a run folder (or `path` itself if it names
// a file), and its record when `record` is given. Throws CheckpointError when
// there is none or one of them is damaged.
std::string latest_checkpoint(const std::string& path, RunRecord* record = nullptr);

// "checkpoint-0.h5" or "checkpoint-1.h5": the two alternate.
std::string checkpoint_name(std::int64_t index);

// This build's version, as checkpoints record it.
const char* demcrete_version();

}  // namespace demcrete
