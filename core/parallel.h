// The project's one parallel loop (batches, the campaign, the experiments).
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace crane {

// Threads for n items when `jobs` are asked for (0 or less: one per core).
inline int Workers(int n, int jobs) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::clamp(jobs > 0 ? jobs : cores, 1, std::max(1, n));
}

// Calls body(i, worker) once for every i in [0, n), on Workers(n, jobs)
// threads; `worker` (in [0, Workers)) names the calling thread, for state a
// caller keeps per thread (a MuJoCo mjData, say). Items are handed out in
// order. The first exception stops handing out items; it is rethrown here
// once every thread has finished the item it was on.
template <class Body>
void ParallelFor(int n, int jobs, Body&& body) {
  if (n <= 0) return;
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int w) {
    for (int i = next++; i < n; i = next++) {
      try {
        body(i, w);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
  };
  const int workers = Workers(n, jobs);
  if (workers == 1) {
    worker(0);
  } else {
    std::vector<std::thread> threads;
    threads.reserve(workers);
    for (int w = 0; w < workers; ++w) threads.emplace_back(worker, w);
    for (auto& t : threads) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace crane
