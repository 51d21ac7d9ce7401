// The arithmetic of the bench's figures: times in milliseconds, the median of a codec's runs,
// ratios Wavemesh / Draco and their geometric means. A figure that could not be measured is
// NaN everywhere, and every function here passes NaN on instead of inventing a value, so that
// the reports can print "-" (markdown) or null (JSON) for it.
#pragma once

#include <chrono>
#include <limits>
#include <vector>

namespace wmbench {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The calling thread's CPU time (user and system: the kernel's work for the memory the codec
// touches is its cost too), not the wall clock: on a shared machine the other processes then
// barely move the figures. Every timed run is single-threaded (EncodeOptions::threads = 1),
// so nothing is missed. steady_clock where the system has no per-thread CPU clock.
struct ThreadCpuClock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<ThreadCpuClock>;
  static constexpr bool is_steady = true;
  static time_point now() noexcept;
};
using Clock = ThreadCpuClock;

double msSince(Clock::time_point start);

// NaN for no value; the mean of the middle two for an even count.
double median(std::vector<double> v);

// a / b, NaN unless both are finite and b is positive.
double ratio(double a, double b);

// Over the finite positive values only (the others are missing figures); NaN when none.
double geomean(const std::vector<double>& values);

}  // namespace wmbench
