// The history CSV reader of `demcrete law`: the input is the file.
#include <cmath>

#include "fuzz_common.hpp"
#include "io/history_csv.hpp"
#include "io/input_bounds.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace demcrete;
  const std::string path = fuzz::write_input(data, size, "demcrete-fuzz-history");
  try {
    const auto rows = read_history_csv(path);
    fuzz::check(!rows.empty(), "an accepted history without rows");
    for (const HistoryRow& r : rows) {
      fuzz::check(std::fabs(r.opening) <= bounds::kMaxLength_m, "u out of bounds");
      fuzz::check(std::fabs(r.tangential) <= bounds::kMaxLength_m, "s out of bounds");
      fuzz::check(std::fabs(r.rotation) <= bounds::kMaxRotation_rad, "theta out of bounds");
    }
  } catch (const InputError& e) {
    fuzz::check_refusal(e);
  }
  return 0;
}
