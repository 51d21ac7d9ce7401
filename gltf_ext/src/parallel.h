// The primitive-level work queue of the encode and decode passes: a fixed number of threads
// (the caller's one among them) take jobs from a shared counter until none is left. Each job
// writes only its own slot; the caller assembles the slots in primitive order afterwards, so
// the result does not depend on the number of threads or on which thread ran what.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <system_error>
#include <vector>

#if !defined(WAVEMESH_NO_THREADS) && (!defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__))
#define WAVEMESH_GLTF_THREADS 1
#include <thread>
#else
#define WAVEMESH_GLTF_THREADS 0
#endif

namespace wavemesh {
namespace gltf {
namespace detail {

// Runs job(order[0]), job(order[1]), ... on min(threads, order.size()) threads, this one
// included, and returns once every job has run. `job` must not throw (each job catches what
// it must report into its slot). Fewer threads than asked are used when the system refuses
// to start more.
inline void runJobs(const std::vector<size_t>& order, int threads, const std::function<void(size_t)>& job) {
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t k; (k = next++) < order.size();) job(order[k]);
  };
#if WAVEMESH_GLTF_THREADS
  std::vector<std::thread> pool;
  const size_t wanted = std::min(order.size(), static_cast<size_t>(std::max(threads, 1)));
  for (size_t k = 1; k < wanted; ++k) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;
    }
  }
  work();
  for (std::thread& t : pool) t.join();
#else
  (void)threads;
  work();
#endif
}

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh
