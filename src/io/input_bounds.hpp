// The physical bounds of every input, in one place (docs/reliability.md, "Input
// bounds and divergence"). The scenario schema (io/scenario.cpp), the particle
// CSV reader, `demcrete law` and `demcrete formula` all read them: a value
// outside is refused with an InputError before any work. They are wide (a DE
// code for concrete slabs never needs more) and keep every product and sum of
// the step finite: |x| <= 1e3 m with radii >= 1e-6 m, velocities <= 1e4 m/s
// and moduli <= 1e13 Pa give forces and energies far below 1e300.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace demcrete::bounds {

inline constexpr double kMaxCoordinate_m = 1e3;      // |x|, |y|, |z| of a DE, a wall point
inline constexpr double kMaxLength_m = 1e3;          // sizes: slab, specimen, missile, FCC block
inline constexpr double kMinRadius_m = 1e-6;         // DE radius
inline constexpr double kMaxRadius_m = 1.0;
inline constexpr double kMaxSpeed_m_s = 1e4;         // each velocity component
inline constexpr double kMinDensity_kg_m3 = 1.0;
inline constexpr double kMaxDensity_kg_m3 = 1e5;
inline constexpr double kMinModulus_pa = 1e3;        // Young's moduli, yield stress
inline constexpr double kMaxModulus_pa = 1e13;       // also every stress
inline constexpr double kMaxGravity_m_s2 = 1e4;      // each component
inline constexpr double kMaxFactor = 1e6;            // dimensionless law factors (zeta, gamma_t, ...)
inline constexpr double kMaxMass_kg = 1e6;           // missile
inline constexpr double kMaxDuration_s = 1e3;        // simulation.duration_s
inline constexpr std::int64_t kMaxSteps = 10'000'000'000;  // simulation.steps, and duration_s / dt
inline constexpr double kMaxStrainRate_s = 1e6;
inline constexpr double kMaxRotation_rad = 1e3;      // `demcrete law` history theta
inline constexpr std::int64_t kMaxParticles = 100'000'000;  // DEs a scenario may ask to build

// Files read as input: regular files under these sizes (docs/reliability.md, "Readers").
inline constexpr std::uintmax_t kMaxScenarioBytes = 1u << 20;            // 1 MiB
inline constexpr std::uintmax_t kMaxParticleCsvBytes = 1ull << 30;       // 1 GiB
inline constexpr std::uintmax_t kMaxHistoryCsvBytes = 64ull << 20;       // 64 MiB

// simulation.name becomes a folder name (out/<name>): a plain file name.
inline constexpr std::size_t kMaxNameLength = 100;

// True for 1..kMaxNameLength letters, digits, '.', '_', '-', not starting with '.'.
inline bool is_plain_name(std::string_view name) {
  if (name.empty() || name.size() > kMaxNameLength || name.front() == '.') return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// A plain name made from any text (a scenario file's stem): other bytes become
// '_', a leading '.' too, cut to kMaxNameLength; "scenario" when nothing is left.
inline std::string plain_name_from(std::string_view text) {
  std::string name;
  for (const char c : text.substr(0, kMaxNameLength)) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    name += ok ? c : '_';
  }
  if (!name.empty() && name.front() == '.') name.front() = '_';
  return name.empty() ? "scenario" : name;
}

}  // namespace demcrete::bounds
