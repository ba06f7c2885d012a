#pragma once
// Splits [0, n) into one contiguous chunk per thread. Results must only depend on the index, never on
// the chunking, so that every thread count gives bit-identical output.
#include <cstddef>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace swicp::registration::detail {

inline constexpr std::size_t kMinItemsPerThread = 512;  // below this a thread costs more than it saves

template <typename ChunkFn>
void parallelChunks(std::size_t n, unsigned threads, ChunkFn&& chunk) {
#ifdef _OPENMP
  if (threads > 1 && n >= 2 * kMinItemsPerThread) {
#pragma omp parallel num_threads(static_cast<int>(threads))
    {
      const auto id = static_cast<std::size_t>(omp_get_thread_num());
      const auto count = static_cast<std::size_t>(omp_get_num_threads());
      chunk(n * id / count, n * (id + 1) / count);
    }
    return;
  }
#else
  (void)threads;
#endif
  chunk(std::size_t{0}, n);
}

inline unsigned resolveThreads(unsigned requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? hw : 1;
}

}  // namespace swicp::registration::detail
