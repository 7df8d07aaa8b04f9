// Scenario files (TOML) and `--set KEY=VALUE` overrides (SPEC 3.8, 7).
//
// One schema table in scenario.cpp lists every key: its dotted name, its type,
// where it goes in Params and its allowed range. Loading, `--set` and
// describe_parameters() all read that table, so a key exists everywhere or
// nowhere. Every user error is an InputError carrying the file and the line of
// the offending TOML node ("--set", line 0 for an override).
#pragma once
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/params.hpp"

namespace demcrete {

// Where a key was given: the scenario file and the line of its value, or "--set", 0.
struct KeyOrigin {
  std::string file;
  long line = 0;
};

class InputError;

struct Scenario {
  Params params;
  std::string file;       // the path as given, or "<embedded:NAME>"
  std::string directory;  // relative paths in the scenario are resolved against it
  std::map<std::string, KeyOrigin> origins;  // every key given, where it was last given

  // An InputError for a rule over `keys`, at the override among them if any, else
  // at the last line among them, else at the scenario file (line 0: all defaults).
  InputError error_at(const std::vector<std::string>& keys, const std::string& message) const;
};

// Reads and checks a scenario file, then applies the overrides in order.
// `sets` holds "dotted.key=VALUE" strings (as from --set).
// Rules beyond the per-key ranges:
//  - simulation.steps and simulation.duration_s may not both be given in the file,
//    nor both in `sets`; an override of one clears the other one given in the file;
//  - packing.r_min_m <= packing.r_max_m;
//  - particles.file given in the file is resolved relative to the file's directory
//    (one given with --set is taken as typed, i.e. relative to the working
//    directory); the resolved path is stored back into params.particles.file;
//    a "free" scenario needs it, and a given one must name an existing file;
//  - simulation.name defaults to the file's stem.
Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& sets);

// The same for a scenario held in memory (the embedded ones): errors name the file
// "<embedded:LABEL>", simulation.name defaults to LABEL, and relative paths are
// resolved against `directory` (taken as is when empty).
Scenario load_scenario_text(const std::string& toml_text, const std::string& label,
                            const std::string& directory, const std::vector<std::string>& sets);

// The same for a scenario's text as a checkpoint keeps it: errors name `file`,
// simulation.name defaults to `default_name`, relative paths resolve against `directory`.
Scenario load_scenario_source(const std::string& toml_text, const std::string& file, const std::string& directory,
                              const std::string& default_name, const std::vector<std::string>& sets);

// Applies one override "dotted.key=VALUE". VALUE is read as a TOML value
// (1.5, 3, true, "text", [0, 0, -9.81]); string keys also take it bare
// (simulation.type=impact). Walls are addressed as walls.N.key (N from 0;
// N equal to the number of walls appends one). Setting simulation.steps clears
// simulation.duration_s and vice versa. Errors: InputError("--set", 0, ...).
void apply_set(Params& p, const std::string& assignment);

// One line per key: dotted key, type, default, allowed range or choices.
std::string describe_parameters();

// Every key of the schema with its value in `p` as --keys shows it (numbers to the
// last bit, strings cut after 60 characters), in the schema's order, then
// walls.N.KEY for each wall: what two scenarios are compared by (tests).
std::vector<std::pair<std::string, std::string>> parameter_values(const Params& p);

}  // namespace demcrete
