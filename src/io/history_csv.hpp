// The prescribed history of `demcrete law` (SPEC 7, single-link driver):
//
//   u_m,s_m,theta_rad
//
// one row per step: the opening u = D - D_init (m), the tangential displacement
// s (m) and the relative rotation theta (rad), absolute values. Comments, blank
// lines and the header follow the one CSV rule of io/input_file.hpp.
#pragma once
#include <string>
#include <vector>

namespace demcrete {

struct HistoryRow {
  double opening;     // m, u = D - D_init
  double tangential;  // m, s
  double rotation;    // rad, theta
  long line;          // in the history file
};

// Throws InputError(path, line, ...) for a file that is not a regular file
// under 64 MiB, a bad header, a bad row, a value out of bounds
// (|u|, |s| <= 1e3 m, |theta| <= 1e3 rad), or no row.
std::vector<HistoryRow> read_history_csv(const std::string& path);

}  // namespace demcrete
