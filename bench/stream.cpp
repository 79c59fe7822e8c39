// STREAM-style triad a[i] = b[i] + s c[i] over arrays much larger than the caches (set
// PDSHELL_STREAM_N for another length): the machine's sustainable memory bandwidth, for the
// kernel's memory-bound rate (docs/performance.md).
//   build/bench/pdshell_stream [threads ...]     (default: 1 2)
// Counts 24 bytes per element (read b, read c, write a), as STREAM does (the write-allocate read
// of a is not counted); first touch is done by the same static schedule so each thread's pages
// are its own. Prints "threads GB/s" per line, the best of 10 repetitions.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  const long n = std::getenv("PDSHELL_STREAM_N") ? std::atol(std::getenv("PDSHELL_STREAM_N"))
                                                 : 100'000'000L;  // 3 × 800 MB, 8× the 300 MB L3 here
  std::vector<int> threads;
  for (int i = 1; i < argc; ++i) threads.push_back(std::atoi(argv[i]));
  if (threads.empty()) threads = {1, 2};
  double* a = static_cast<double*>(std::malloc(sizeof(double) * n));
  double* b = static_cast<double*>(std::malloc(sizeof(double) * n));
  double* c = static_cast<double*>(std::malloc(sizeof(double) * n));
  if (!a || !b || !c) return 1;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) a[i] = 0.0, b[i] = 1.0, c[i] = 2.0;
  const double s = 3.0;
  for (int nt : threads) {
    omp_set_num_threads(nt);
    double best = 1e300;
    for (int rep = 0; rep < 10; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static)
      for (long i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best = std::min(best, dt);
    }
    // Keep the result observable so the loop is not removed.
    std::printf("%d %.3f %g\n", nt, 24.0 * n / best / 1e9, a[n / 2]);
  }
  std::free(a), std::free(b), std::free(c);
  return 0;
}
