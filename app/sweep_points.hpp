// The points of a sweep (the product of its --vary lists) and its table, sweep.csv.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace demcrete::app {

struct VariedKey {
  std::string key;                  // a scenario key, as --set names it
  std::vector<std::string> values;  // as given: scalars (numbers, true/false, plain words)
};

struct SweepPoint {
  std::string name;               // its folder: "key-value", joined by "_" over the varied keys
  std::vector<std::string> sets;  // "key=value" for each varied key
  std::vector<std::string> values;
};

// "KEY=V1,V2,..." for each --vary; an InputError("--vary", ...) for an empty or
// repeated key, a key also given with --set, an empty value, a value that is not
// a plain scalar (letters, digits, . _ + -), or more than 10,000 points.
std::vector<VariedKey> parse_vary(const std::vector<std::string>& vary, const std::vector<std::string>& sets);

// The product of the lists, the first key varying slowest.
std::vector<SweepPoint> sweep_points(const std::vector<VariedKey>& varied);

struct SweepTable {
  std::string csv;
  std::size_t completed = 0;
};

// One row per point, in point order: the varied values, the point's status
// (completed, stopped: a checkpointed run not yet finished, missing: no result),
// the figures of its summary.json, and its folder.
SweepTable collect_sweep(const std::filesystem::path& folder, const std::vector<VariedKey>& varied,
                         const std::vector<SweepPoint>& points);

}  // namespace demcrete::app
