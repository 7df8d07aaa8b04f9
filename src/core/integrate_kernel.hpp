// The per-DE arithmetic of the integration (SPEC 2: leapfrog, Cundall local
// damping), written as straight-line arithmetic over the xyz triples with the
// cases (free, fully fixed, z prescribed) as selects, so that the compiler
// vectorises it: the divisions by m and I were most of the integration's time.
// Compiled for the baseline, AVX2 and AVX-512 processors, chosen at run time,
// like the link kernel, with the same bits (no contraction, CMakeLists.txt).
// Each DE's energy terms come out per DE; the caller sums them in DE order.
#pragma once
#include <cstddef>
#include <cstdint>

namespace demcrete {

inline constexpr std::size_t kIntegrateChunk = 256;

struct IntegrateContext {
  const double* mass;            // kg
  const double* radius;          // m (I = 0.4 m R^2)
  const std::uint8_t* fixed;     // ParticleStore::fixed
  const double* force;           // xyz per DE, N: the interactions' sum at t
  const double* torque;          // xyz per DE, N m
  double* position;              // xyz per DE, m: advanced to t + dt
  double* velocity;              // xyz per DE, m/s: t - dt/2 in, t + dt/2 out
  double* angular_velocity;      // xyz per DE, rad/s: the same
  double gravity[3];             // m/s^2
  double step;                   // s
  double alpha;                  // Cundall damping coefficient
};

// Per DE of the chunk (J, except speed2 in m^2/s^2): what each energy sum of
// the step takes from it (0 where it takes nothing).
struct IntegrateTerms {
  double kinetic[kIntegrateChunk];   // (1/2) m v(t - dt/2).v(t + dt/2) + the same for the spin
  double damping[kIntegrateChunk];   // (F_d . v_mid + M_d . w_mid) dt: minus what the damping took
  double gravity[kIntegrateChunk];   // m g . v_mid dt, the work of gravity
  double boundary[kIntegrateChunk];  // (F . v + M . w) dt of a fully fixed DE, F_z v_z dt of a z-prescribed one:
                                     // the boundary does minus it
  double speed2[kIntegrateChunk];    // |v(t + dt/2)|^2
};

// DEs [begin, begin + count), count <= kIntegrateChunk.
void integrate_chunk(const IntegrateContext& c, std::size_t begin, int count, IntegrateTerms& terms);

}  // namespace demcrete
