// How figures are written as text, the same way in the markdown tables, the SVG plots and the
// progress lines: printf-style formatting into a std::string, and the fixed formats of
// counts, ratios, milliseconds and distances, "-" for a missing (NaN) figure.
#pragma once

#include <cstdint>
#include <string>

namespace wmbench {

// printf into a std::string, of any length.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// Fixed-point with `digits` decimals, "-" for a missing figure.
std::string fixed(double x, int digits);

// Milliseconds with about three significant digits.
std::string millis(double ms);

// A distance as a fraction of the bounding-box diagonal, three significant digits.
std::string distance(double x);

std::string integer(uint64_t x);

// One line "wavemesh-bench: MESSAGE" on stderr: progress and problems, kept off stdout, which
// carries the tables only.
void progress(const std::string& message);

}  // namespace wmbench
