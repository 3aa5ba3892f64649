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

}  // namespace aof
