// The particle CSV reader: the input is the file.
#include <cmath>

#include "fuzz_common.hpp"
#include "io/input_bounds.hpp"
#include "io/particles_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace demcrete;
  const std::string path = fuzz::write_input(data, size, "demcrete-fuzz-particles");
  try {
    for (const ParticleRecord& r : read_particles_csv(path)) {
      for (int k = 0; k < 3; ++k) {
        fuzz::check(std::fabs(r.position[k]) <= bounds::kMaxCoordinate_m, "a coordinate out of bounds");
        fuzz::check(std::fabs(r.velocity[k]) <= bounds::kMaxSpeed_m_s, "a velocity out of bounds");
      }
      fuzz::check(r.radius >= bounds::kMinRadius_m && r.radius <= bounds::kMaxRadius_m, "a radius out of bounds");
    }
  } catch (const InputError& e) {
    fuzz::check_refusal(e);
  }
  return 0;
}
