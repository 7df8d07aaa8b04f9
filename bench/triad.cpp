// A STREAM-like triad, a[i] = b[i] + s c[i], to measure the memory bandwidth
// this machine gives the step (the step's bytes per DE against this
// bound, docs/performance.md). Prints GB/s with STREAM's count (24 bytes per
// element: two reads and one write; the write-allocate read is not counted).
//   build/bench/demcrete_triad [MiB_per_array=256] [repetitions=10]   (OMP_NUM_THREADS sets the threads)
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>

int main(int argc, char** argv) {
  const std::size_t mib = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 256;
  const int repetitions = argc > 2 ? std::atoi(argv[2]) : 10;
  const long n = static_cast<long>(mib * 1024 * 1024 / sizeof(double));
  std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
  // First touch by the threads that will use each part (static schedule, as below).
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    a[i] = 0.0;
    b[i] = 1.0;
    c[i] = 2.0;
  }
  const double scalar = 3.0;
  double best = 1e300;
  for (int r = 0; r < repetitions; ++r) {
    const double start = omp_get_wtime();
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) a[i] = b[i] + scalar * c[i];
    best = std::min(best, omp_get_wtime() - start);
  }
  const double bytes = 3.0 * sizeof(double) * static_cast<double>(n);
  std::printf("triad: %d threads, 3 arrays of %zu MiB, best of %d: %.3f ms, %.2f GB/s (check %g)\n",
              omp_get_max_threads(), mib, repetitions, best * 1e3, bytes / best * 1e-9, a[n / 2]);
  return 0;
}
