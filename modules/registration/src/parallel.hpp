#pragma once
// Splits [0, n) into one contiguous chunk per thread. Results must only depend on the index, never on
// the chunking, so that every thread count gives bit-identical output.
//
// Plain std::thread rather than OpenMP: on a shared, oversubscribed machine OpenMP's spinning barrier
// made two threads twice as slow as one (docs/performance.md); a join simply sleeps. Starting a
// thread costs ~20-50 µs, small against one correspondence search (~2 ms).
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace swicp::registration::detail {

inline constexpr std::size_t kMinItemsPerThread = 512;  // below this a thread costs more than it saves

inline unsigned resolveThreads(unsigned requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? hw : 1;
}

/// Calls chunk(id, begin, end) for chunk id of the split, which depends only on n and threads.
template <typename ChunkFn>
void parallelIndexedChunks(std::size_t n, unsigned threads, ChunkFn&& chunk) {
  const std::size_t useful = std::max<std::size_t>(n / kMinItemsPerThread, 1);
  const std::size_t count = std::min<std::size_t>(threads, useful);
  if (count <= 1) {
    chunk(std::size_t{0}, std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(count - 1);
  for (std::size_t id = 1; id < count; ++id)
    workers.emplace_back([&chunk, n, id, count] { chunk(id, n * id / count, n * (id + 1) / count); });
  chunk(std::size_t{0}, std::size_t{0}, n / count);
  for (std::thread& w : workers) w.join();
}

template <typename ChunkFn>
void parallelChunks(std::size_t n, unsigned threads, ChunkFn&& chunk) {
  parallelIndexedChunks(n, threads,
                        [&chunk](std::size_t /*id*/, std::size_t begin, std::size_t end) { chunk(begin, end); });
}

}  // namespace swicp::registration::detail
