// Wall-clock time per phase of the step, for the end-of-run table (as LAMMPS prints).
#pragma once
#include <omp.h>

#include <array>

namespace demcrete {

enum class Phase { Neighbour = 0, Forces, Integration, Output, Other, Count };

struct PhaseTimers {
  std::array<double, static_cast<int>(Phase::Count)> seconds{};
  void add(Phase p, double s) { seconds[static_cast<int>(p)] += s; }
  double total() const {
    double t = 0;
    for (double s : seconds) t += s;
    return t;
  }
  static const char* name(Phase p) {
    switch (p) {
      case Phase::Neighbour: return "Neighbour";
      case Phase::Forces: return "Forces";
      case Phase::Integration: return "Integrate";
      case Phase::Output: return "Output";
      case Phase::Other: return "Other";
      case Phase::Count: break;
    }
    return "?";
  }
};

// Adds the lifetime of the scope to one phase.
class ScopedPhase {
 public:
  ScopedPhase(PhaseTimers& t, Phase p) : timers_(t), phase_(p), start_(omp_get_wtime()) {}
  ~ScopedPhase() { timers_.add(phase_, omp_get_wtime() - start_); }
  ScopedPhase(const ScopedPhase&) = delete;
  ScopedPhase& operator=(const ScopedPhase&) = delete;

 private:
  PhaseTimers& timers_;
  Phase phase_;
  double start_;
};

}  // namespace demcrete
