#include "text_format.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace wmbench {

std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args, again;
  va_start(args, fmt);
  va_copy(again, args);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  std::string out;
  if (n >= 0 && static_cast<size_t>(n) < sizeof buf) {
    out.assign(buf, static_cast<size_t>(n));
  } else if (n >= 0) {  // longer than the buffer: format again at full length
    out.resize(static_cast<size_t>(n) + 1);
    std::vsnprintf(&out[0], out.size(), fmt, again);
    out.resize(static_cast<size_t>(n));
  }
  va_end(again);
  return out;
}

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  return format("%.*f", digits, x);
}

std::string millis(double ms) {
  if (!std::isfinite(ms)) return "-";
  return fixed(ms, ms < 10 ? 3 : ms < 1000 ? 2 : 1);
}

std::string distance(double x) {
  if (!std::isfinite(x)) return "-";
  return format("%.3e", x);
}

std::string integer(uint64_t x) { return std::to_string(x); }

void progress(const std::string& message) { std::fprintf(stderr, "wavemesh-bench: %s\n", message.c_str()); }

}  // namespace wmbench
