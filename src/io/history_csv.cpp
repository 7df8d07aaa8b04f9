#include "io/history_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "io/input_bounds.hpp"
#include "io/input_file.hpp"

namespace demcrete {
namespace {

// A whole-string finite number, or false.
bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE && std::isfinite(value);
}

}  // namespace

std::vector<HistoryRow> read_history_csv(const std::string& file) {
  static const char* const kColumns[3] = {"u_m", "s_m", "theta_rad"};
  static const char* const kUnits[3] = {"m", "m", "rad"};
  const double limits[3] = {bounds::kMaxLength_m, bounds::kMaxLength_m, bounds::kMaxRotation_rad};
  // The particle CSV's rule for comments, blank lines and the header (io/input_file.hpp).
  CsvLines lines(file, bounds::kMaxHistoryCsvBytes, "history CSV", "u_m,s_m,theta_rad");
  const std::string_view header_line = lines.header();
  const auto header = split_csv_fields(header_line);
  if (header.size() != 3 || header[0] != kColumns[0] || header[1] != kColumns[1] || header[2] != kColumns[2])
    throw InputError(file, lines.header_line(), "header is " + quote_input(header_line) + "; expected u_m,s_m,theta_rad");

  std::vector<HistoryRow> rows;
  std::string_view line;
  while (lines.next_row(line)) {
    const auto cells = split_csv_fields(line);
    if (cells.size() != 3)
      throw InputError(file, lines.line(), std::to_string(cells.size()) + " cells; expected 3 (u_m,s_m,theta_rad)");
    double values[3];
    for (int k = 0; k < 3; ++k) {
      if (!parse_number(std::string(cells[k]), values[k]))
        throw InputError(file, lines.line(), std::string(kColumns[k]) + " is " + quote_input(cells[k]) +
                                                 "; expected a finite number in " + kUnits[k]);
      if (!(std::fabs(values[k]) <= limits[k]))
        throw InputError(file, lines.line(), std::string(kColumns[k]) + " is " + quote_input(cells[k]) +
                                                 ", out of range; expected a number in [-" +
                                                 std::to_string(static_cast<long>(limits[k])) + ", " +
                                                 std::to_string(static_cast<long>(limits[k])) + "] " + kUnits[k]);
    }
    rows.push_back({values[0], values[1], values[2], lines.line()});
  }
  return rows;
}

}  // namespace demcrete
