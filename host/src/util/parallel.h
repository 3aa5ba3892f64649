// A minimal parallel loop over independent items: item i runs on thread i % threads, so
// results are the same for any thread count when each item is computed on its own.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace aof {

template <typename Body>
void parallelFor(std::size_t count, Body body, unsigned maxThreads = 16) {
  const unsigned threads = std::max(1u, std::min({maxThreads, std::thread::hardware_concurrency(),
                                                  static_cast<unsigned>(std::max<std::size_t>(count, 1))}));
  std::vector<std::thread> workers;
  for (unsigned w = 0; w < threads; ++w)
    workers.emplace_back([&, w] {
      for (std::size_t i = w; i < count; i += threads) body(i);
    });
  for (auto& worker : workers) worker.join();
}

// parallelFor over `count` items, `chunk` at a time, calling progress(done, count) after each
// chunk (long loops that report as they go; `progress` may be empty).
template <typename Progress, typename Body>
void parallelForInChunks(std::size_t count, std::size_t chunk, const Progress& progress, Body body) {
  for (std::size_t begin = 0; begin < count; begin += chunk) {
    const std::size_t size = std::min(chunk, count - begin);
    parallelFor(size, [&](std::size_t offset) { body(begin + offset); });
    if (progress) progress(begin + size, count);
  }
}

}  // namespace aof
