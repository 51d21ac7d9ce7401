#include "stats.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <ctime>

namespace wmbench {

ThreadCpuClock::time_point ThreadCpuClock::now() noexcept {
#ifdef CLOCK_THREAD_CPUTIME_ID
  timespec t;
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t) == 0)
    return time_point(duration(static_cast<rep>(t.tv_sec) * 1000000000 + t.tv_nsec));
#endif
  return time_point(std::chrono::duration_cast<duration>(std::chrono::steady_clock::now().time_since_epoch()));
}

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double ratio(double a, double b) {
  return (std::isfinite(a) && std::isfinite(b) && b > 0) ? a / b : kNaN;
}

double geomean(const std::vector<double>& values) {
  double sum = 0;
  size_t n = 0;
  for (double x : values) {
    if (std::isfinite(x) && x > 0) {
      sum += std::log(x);
      ++n;
    }
  }
  return n ? std::exp(sum / static_cast<double>(n)) : kNaN;
}

}  // namespace wmbench
