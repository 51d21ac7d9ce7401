// Readers and writers for OBJ, OFF, PLY and STL triangle meshes (see mesh_io.h).
//
// Every reader works on the whole file held in memory, walks it with bounds-checked cursors
// and reports the first problem it meets by throwing a ParseError that readMesh turns into
// the `error` string. Nothing here trusts a count read from a file: reservations are bounded
// by what the remaining bytes could hold, and every read checks the end of the buffer.
#include "mesh_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace meshio {
namespace {

using wavemesh::Mesh;

constexpr uint64_t kMaxVertices = std::numeric_limits<uint32_t>::max();

// ------------------------------------------------------------------------------------------
// Errors

struct ParseError {
  std::string message;
};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw ParseError{path + ": " + what};
}

[[noreturn]] void failAt(const std::string& path, size_t line, const std::string& what) {
  throw ParseError{path + ":" + std::to_string(line) + ": " + what};
}

// A token quoted for an error message, cut short and with unprintable bytes escaped.
std::string quote(std::string_view token) {
  std::string out = "'";
  size_t n = std::min<size_t>(token.size(), 40);
  for (size_t i = 0; i < n; ++i) {
    unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (token.size() > n) out += "...";
  out += "'";
  return out;
}

std::string lowerExtension(const std::string& path) {
  size_t slash = path.find_last_of('/');
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return ext;
}

// ------------------------------------------------------------------------------------------
// Number parsing (locale-independent, whole token or nothing)

// Drops one leading '+' (from_chars takes no plus sign). False where what is left cannot be
// a number for that reason: nothing, a second '+', or "+-1".
bool skipPlusSign(const char** b, const char* e) {
  if (*b != e && **b == '+') {
    ++*b;
    if (*b != e && **b == '-') return false;
  }
  return *b != e && **b != '+';
}

// Parses a float or double the way strtof/strtod would (round to nearest, overflow to +-inf,
// underflow to zero or a subnormal) but only accepts a token made entirely of one number.
template <typename Real>
bool parseReal(std::string_view token, Real* out) {
  static_assert(std::is_same_v<Real, float> || std::is_same_v<Real, double>);
  const char* b = token.data();
  const char* e = b + token.size();
  if (!skipPlusSign(&b, e)) return false;
  Real v = 0;
  auto r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ptr != e) return false;
  if (r.ec == std::errc()) {
    *out = v;
    return true;
  }
  if (r.ec != std::errc::result_out_of_range) return false;
  // Out of range: the syntax is fine, let strtof/strtod round it (to +-inf or +-0/subnormal).
  std::string copy(b, e);
  char* end = nullptr;
  Real w;
  if constexpr (std::is_same_v<Real, float>) {
    w = std::strtof(copy.c_str(), &end);
  } else {
    w = std::strtod(copy.c_str(), &end);
  }
  if (end != copy.c_str() + copy.size()) return false;
  *out = w;
  return true;
}

bool parseFloat(std::string_view token, float* out) { return parseReal(token, out); }

bool parseDouble(std::string_view token, double* out) { return parseReal(token, out); }

bool parseInt(std::string_view token, int64_t* out) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (!skipPlusSign(&b, e)) return false;
  int64_t v = 0;
  auto r = std::from_chars(b, e, v, 10);
  if (r.ec != std::errc() || r.ptr != e) return false;
  *out = v;
  return true;
}

// A double converted to float without undefined behaviour for values beyond float range.
float toFloat(double d) {
  if (std::isnan(d)) return std::numeric_limits<float>::quiet_NaN();
  if (d > static_cast<double>(std::numeric_limits<float>::max()))
    return std::numeric_limits<float>::infinity();
  if (d < -static_cast<double>(std::numeric_limits<float>::max()))
    return -std::numeric_limits<float>::infinity();
  return static_cast<float>(d);
}

// ------------------------------------------------------------------------------------------
// Text cursors

inline bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Splits text into lines. A file with no '\n' but some '\r' (old Mac) splits on '\r'.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {
    if (!std::memchr(p_, '\n', text.size()) && std::memchr(p_, '\r', text.size())) sep_ = '\r';
  }
  bool next(std::string_view* line) {
    if (p_ >= end_) return false;
    const char* nl = static_cast<const char*>(std::memchr(p_, sep_, static_cast<size_t>(end_ - p_)));
    const char* e = nl ? nl : end_;
    *line = std::string_view(p_, static_cast<size_t>(e - p_));
    p_ = nl ? nl + 1 : end_;
    ++line_;
    return true;
  }
  size_t line() const { return line_; }  // number of the line last returned, from 1

 private:
  const char* p_;
  const char* end_;
  char sep_ = '\n';
  size_t line_ = 0;
};

// Splits one line into blank-separated tokens.
class Tokens {
 public:
  Tokens() = default;
  explicit Tokens(std::string_view line) : p_(line.data()), end_(line.data() + line.size()) {}
  bool next(std::string_view* token) {
    while (p_ < end_ && isBlank(*p_)) ++p_;
    if (p_ == end_) return false;
    const char* b = p_;
    while (p_ < end_ && !isBlank(*p_)) ++p_;
    *token = std::string_view(b, static_cast<size_t>(p_ - b));
    return true;
  }
  bool empty() {
    while (p_ < end_ && isBlank(*p_)) ++p_;
    return p_ == end_;
  }

 private:
  const char* p_ = nullptr;
  const char* end_ = nullptr;
};

std::string_view stripComment(std::string_view line) {
  size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

// Appends the fan (v0, vi, vi+1) of a polygon, keeping its orientation.
void appendFan(const std::vector<uint32_t>& poly, std::vector<uint32_t>* indices) {
  for (size_t i = 1; i + 1 < poly.size(); ++i) {
    indices->push_back(poly[0]);
    indices->push_back(poly[i]);
    indices->push_back(poly[i + 1]);
  }
}

// Capacity worth reserving for `count` items of at least `min_bytes` each in `bytes_left`.
size_t boundedReserve(uint64_t count, size_t bytes_left, size_t min_bytes) {
  uint64_t fit = bytes_left / std::max<size_t>(min_bytes, 1);
  return static_cast<size_t>(std::min<uint64_t>(count, fit));
}

// ------------------------------------------------------------------------------------------
// OBJ

void readObj(const std::string& path, std::string_view text, Mesh* mesh, ReadReport* report) {
  LineReader lines(text);
  std::vector<uint32_t> poly;
  std::vector<float>& pos = mesh->positions;
  std::vector<uint32_t>& idx = mesh->indices;
  // Positive indices may point forward (some writers do); they are checked at the end.
  uint64_t max_index = 0;
  size_t max_index_line = 0;
  bool any_index = false;
  std::string_view line;
  while (lines.next(&line)) {
    Tokens tokens(stripComment(line));
    std::string_view key;
    if (!tokens.next(&key)) continue;
    if (key == "v") {
      float xyz[3];
      std::string_view t;
      for (float& c : xyz) {
        if (!tokens.next(&t)) failAt(path, lines.line(), "vertex needs 3 coordinates");
        if (!parseFloat(t, &c)) failAt(path, lines.line(), "malformed number " + quote(t));
      }
      // Optional w (or the x y z r g b colour extension): must still be numbers.
      while (tokens.next(&t)) {
        float ignored;
        if (!parseFloat(t, &ignored)) failAt(path, lines.line(), "malformed number " + quote(t));
      }
      if (pos.size() / 3 >= kMaxVertices) failAt(path, lines.line(), "too many vertices");
      pos.insert(pos.end(), xyz, xyz + 3);
    } else if (key == "f") {
      poly.clear();
      std::string_view t;
      const int64_t vcount = static_cast<int64_t>(pos.size() / 3);
      while (tokens.next(&t)) {
        // i, i/t, i//n or i/t/n: the texture and normal indices are checked, then ignored.
        size_t slash = t.find('/');
        std::string_view vpart = t.substr(0, slash);
        int64_t v = 0;
        if (!parseInt(vpart, &v)) failAt(path, lines.line(), "malformed face index " + quote(t));
        if (slash != std::string_view::npos) {
          std::string_view rest = t.substr(slash + 1);
          size_t slash2 = rest.find('/');
          std::string_view tpart = rest.substr(0, slash2);
          std::string_view npart =
              slash2 == std::string_view::npos ? std::string_view() : rest.substr(slash2 + 1);
          int64_t ignored = 0;
          bool ok = (tpart.empty() || parseInt(tpart, &ignored)) &&
                    (npart.empty() || parseInt(npart, &ignored)) &&
                    npart.find('/') == std::string_view::npos &&
                    !(slash2 != std::string_view::npos && npart.empty() && tpart.empty());
          if (!ok) failAt(path, lines.line(), "malformed face index " + quote(t));
        }
        uint64_t resolved = 0;
        if (v > 0) {
          resolved = static_cast<uint64_t>(v - 1);
          if (resolved >= kMaxVertices) {
            failAt(path, lines.line(), "vertex index " + std::to_string(v) + " out of range");
          }
          if (!any_index || resolved > max_index) {
            max_index = resolved;
            max_index_line = lines.line();
            any_index = true;
          }
        } else if (v < 0) {
          if (v < -vcount) {
            failAt(path, lines.line(),
                   "relative vertex index " + std::to_string(v) + " out of range (" +
                       std::to_string(vcount) + " vertices so far)");
          }
          resolved = static_cast<uint64_t>(vcount + v);
        } else {
          failAt(path, lines.line(), "vertex index 0 (OBJ indices start at 1)");
        }
        poly.push_back(static_cast<uint32_t>(resolved));
      }
      if (poly.size() < 3) {
        failAt(path, lines.line(),
               "face with " + std::to_string(poly.size()) + " vertices (at least 3 needed)");
      }
      ++report->faces;
      if (poly.size() > 3) ++report->polygons;
      appendFan(poly, &idx);
    }
    // Everything else (vt vn vp g o s usemtl mtllib l p ...) carries nothing we keep.
  }
  const uint64_t vcount = pos.size() / 3;
  if (any_index && max_index >= vcount) {
    failAt(path, max_index_line,
           "vertex index " + std::to_string(max_index + 1) + " out of range (the file has " +
               std::to_string(vcount) + " vertices)");
  }
  report->format = "OBJ";
}

// ------------------------------------------------------------------------------------------
// OFF

void readOff(const std::string& path, std::string_view text, Mesh* mesh, ReadReport* report) {
  LineReader lines(text);
  std::string_view line;
  // Next line with a token on it (comments and blank lines skipped).
  auto nextLine = [&](Tokens* tokens) {
    while (lines.next(&line)) {
      *tokens = Tokens(stripComment(line));
      if (!tokens->empty()) return true;
    }
    return false;
  };
  auto readCount = [&](Tokens* tokens, const char* what, bool required, uint64_t* out) {
    std::string_view t;
    if (!tokens->next(&t)) {
      if (required) failAt(path, lines.line(), std::string("missing ") + what + " count");
      return false;
    }
    int64_t v = 0;
    if (!parseInt(t, &v) || v < 0) {
      failAt(path, lines.line(), std::string("malformed ") + what + " count " + quote(t));
    }
    *out = static_cast<uint64_t>(v);
    return true;
  };

  Tokens tokens;
  if (!nextLine(&tokens)) fail(path, "empty file (no OFF header or counts)");
  {
    Tokens peek = tokens;
    std::string_view first;
    peek.next(&first);
    std::string upper(first);
    for (char& c : upper) {
      if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
    }
    if (upper.size() >= 3 && upper.compare(upper.size() - 3, 3, "OFF") == 0) {
      // [ST][C][N][4][n]OFF: only the positions are read, whatever else a vertex carries.
      std::string prefix = upper.substr(0, upper.size() - 3);
      if (prefix.find_first_not_of("STCN4") != std::string::npos) {
        failAt(path, lines.line(), "unknown OFF header " + quote(first));
      }
      bool has_dimension = first.size() > 3 && first[first.size() - 4] == 'n';
      tokens = peek;
      std::string_view t;
      Tokens after = tokens;
      if (after.next(&t) && (t == "BINARY" || t == "binary")) {
        failAt(path, lines.line(), "binary OFF is not supported");
      }
      if (tokens.empty() && !nextLine(&tokens)) fail(path, "no vertex/face counts after the header");
      if (has_dimension) {
        uint64_t dim = 0;
        readCount(&tokens, "dimension", true, &dim);
        if (dim < 3) failAt(path, lines.line(), "dimension " + std::to_string(dim) + " below 3");
        if (tokens.empty() && !nextLine(&tokens)) fail(path, "no vertex/face counts after the header");
      }
    } else {
      int64_t ignored;
      if (!parseInt(first, &ignored)) {
        failAt(path, lines.line(), "expected an OFF header or vertex/face counts, found " + quote(first));
      }
    }
  }
  uint64_t nv = 0, nf = 0, ne = 0;
  readCount(&tokens, "vertex", true, &nv);
  readCount(&tokens, "face", true, &nf);
  readCount(&tokens, "edge", false, &ne);
  if (nv > kMaxVertices) failAt(path, lines.line(), "too many vertices (" + std::to_string(nv) + ")");
  const size_t counts_line = lines.line();

  std::vector<float>& pos = mesh->positions;
  std::vector<uint32_t>& idx = mesh->indices;
  pos.reserve(3 * boundedReserve(nv, text.size(), 6));
  idx.reserve(3 * boundedReserve(nf, text.size(), 8));
  std::string_view t;
  for (uint64_t i = 0; i < nv; ++i) {
    if (!nextLine(&tokens)) {
      failAt(path, lines.line(),
             "file ends after " + std::to_string(i) + " of " + std::to_string(nv) +
                 " vertices (counts on line " + std::to_string(counts_line) + ")");
    }
    for (int c = 0; c < 3; ++c) {
      float v = 0;
      if (!tokens.next(&t)) failAt(path, lines.line(), "vertex needs 3 coordinates");
      if (!parseFloat(t, &v)) failAt(path, lines.line(), "malformed number " + quote(t));
      pos.push_back(v);
    }
    // The rest of the line (colour, normal, texture coordinates, 4th coordinate) is ignored.
  }
  std::vector<uint32_t> poly;
  for (uint64_t f = 0; f < nf; ++f) {
    if (!nextLine(&tokens)) {
      failAt(path, lines.line(),
             "file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
                 " faces (counts on line " + std::to_string(counts_line) + ")");
    }
    int64_t n = 0;
    tokens.next(&t);
    if (!parseInt(t, &n)) failAt(path, lines.line(), "malformed face size " + quote(t));
    if (n < 3) {
      failAt(path, lines.line(), "face with " + std::to_string(n) + " vertices (at least 3 needed)");
    }
    poly.clear();
    for (int64_t k = 0; k < n; ++k) {
      int64_t v = 0;
      if (!tokens.next(&t)) {
        failAt(path, lines.line(),
               "face has " + std::to_string(k) + " of its " + std::to_string(n) + " vertex indices");
      }
      if (!parseInt(t, &v)) failAt(path, lines.line(), "malformed vertex index " + quote(t));
      if (v < 0 || static_cast<uint64_t>(v) >= nv) {
        failAt(path, lines.line(),
               "vertex index " + std::to_string(v) + " out of range (" + std::to_string(nv) +
                   " vertices)");
      }
      poly.push_back(static_cast<uint32_t>(v));
    }
    // An optional colour may follow; it is ignored.
    ++report->faces;
    if (poly.size() > 3) ++report->polygons;
    appendFan(poly, &idx);
  }
  report->format = "OFF";
}

// ------------------------------------------------------------------------------------------
// PLY

enum class PlyType : uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool plyTypeFromName(std::string_view n, PlyType* t) {
  struct Entry {
    const char* name;
    PlyType type;
  };
  static const Entry kTypes[] = {
      {"char", PlyType::kInt8},     {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},   {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16}, {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},   {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32}, {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64},
  };
  for (const Entry& e : kTypes) {
    if (n == e.name) {
      *t = e.type;
      return true;
    }
  }
  return false;
}

size_t plySize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

bool plyIsFloat(PlyType t) { return t == PlyType::kFloat32 || t == PlyType::kFloat64; }

struct PlyProperty {
  std::string name;
  bool list = false;
  PlyType count_type = PlyType::kUint8;  // lists only
  PlyType type = PlyType::kFloat32;      // the scalar, or the list items
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> props;
};

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

// A double holding an integer exactly, converted to int64 (false if it is not one).
bool integralValue(double d, int64_t* out) {
  if (!(d >= -9.0e15 && d <= 9.0e15) || std::floor(d) != d) return false;
  *out = static_cast<int64_t>(d);
  return true;
}

// Values of binary PLY data, read with bounds checks.
class PlyBinarySource {
 public:
  PlyBinarySource(const std::string& path, const uint8_t* begin, const uint8_t* end, bool big)
      : path_(path), begin_(begin), p_(begin), end_(end), big_(big) {}

  size_t remaining() const { return static_cast<size_t>(end_ - p_); }

  bool readFloat(PlyType t, float* out) {
    if (t == PlyType::kFloat32) {  // kept bit for bit
      uint32_t bits;
      if (!load32(&bits)) return false;
      std::memcpy(out, &bits, 4);
      return true;
    }
    if (plyIsFloat(t)) {
      double d = 0;
      if (!readDouble(&d)) return false;
      *out = toFloat(d);
      return true;
    }
    int64_t v = 0;
    if (!readIntegerType(t, &v)) return false;
    *out = static_cast<float>(v);
    return true;
  }

  // An integer value of any type; false at the end of the data or for a fractional float.
  bool readInt(PlyType t, int64_t* out) {
    if (t == PlyType::kFloat32) {
      float f;
      if (!readFloat(t, &f)) return false;
      if (!integralValue(f, out)) return notIntegral(f);
      return true;
    }
    if (t == PlyType::kFloat64) {
      double d;
      if (!readDouble(&d)) return false;
      if (!integralValue(d, out)) return notIntegral(d);
      return true;
    }
    return readIntegerType(t, out);
  }

  bool skip(PlyType t, uint64_t n) {
    uint64_t bytes = plySize(t);
    if (n > remaining() / bytes) {
      eof_ = true;
      return false;
    }
    p_ += n * bytes;
    return true;
  }

  // Skips `n` items that are all scalars of total size `stride`.
  bool skipRecords(uint64_t n, size_t stride) {
    if (stride == 0) return true;
    if (n > remaining() / stride) {
      eof_ = true;
      return false;
    }
    p_ += n * stride;
    return true;
  }

  [[noreturn]] void failIn(const std::string& context) const {
    if (eof_) fail(path_, "binary data ends inside " + context);
    fail(path_, bad_ + " in " + context + " (byte " + std::to_string(p_ - begin_) + ")");
  }

 private:
  bool need(size_t n) {
    if (remaining() < n) {
      eof_ = true;
      return false;
    }
    return true;
  }
  bool load16(uint16_t* v) {
    if (!need(2)) return false;
    *v = big_ ? static_cast<uint16_t>(p_[0] << 8 | p_[1]) : static_cast<uint16_t>(p_[1] << 8 | p_[0]);
    p_ += 2;
    return true;
  }
  bool load32(uint32_t* v) {
    if (!need(4)) return false;
    if (big_) {
      *v = uint32_t(p_[0]) << 24 | uint32_t(p_[1]) << 16 | uint32_t(p_[2]) << 8 | uint32_t(p_[3]);
    } else {
      *v = uint32_t(p_[3]) << 24 | uint32_t(p_[2]) << 16 | uint32_t(p_[1]) << 8 | uint32_t(p_[0]);
    }
    p_ += 4;
    return true;
  }
  bool readDouble(double* d) {
    if (!need(8)) return false;
    uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) {
      int shift = big_ ? 8 * (7 - i) : 8 * i;
      bits |= uint64_t(p_[i]) << shift;
    }
    p_ += 8;
    std::memcpy(d, &bits, 8);
    return true;
  }
  bool readIntegerType(PlyType t, int64_t* out) {
    switch (t) {
      case PlyType::kInt8:
      case PlyType::kUint8: {
        if (!need(1)) return false;
        uint8_t b = *p_++;
        *out = t == PlyType::kInt8 ? int64_t(static_cast<int8_t>(b)) : int64_t(b);
        return true;
      }
      case PlyType::kInt16:
      case PlyType::kUint16: {
        uint16_t v;
        if (!load16(&v)) return false;
        *out = t == PlyType::kInt16 ? int64_t(static_cast<int16_t>(v)) : int64_t(v);
        return true;
      }
      case PlyType::kInt32:
      case PlyType::kUint32: {
        uint32_t v;
        if (!load32(&v)) return false;
        *out = t == PlyType::kInt32 ? int64_t(static_cast<int32_t>(v)) : int64_t(v);
        return true;
      }
      default:
        return false;
    }
  }
  bool notIntegral(double d) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", d);
    bad_ = std::string("non-integer value ") + buf;
    return false;
  }

  const std::string& path_;
  const uint8_t* begin_;
  const uint8_t* p_;
  const uint8_t* end_;
  bool big_;
  bool eof_ = false;
  std::string bad_;
};

// Values of ASCII PLY data: blank- or newline-separated tokens.
class PlyAsciiSource {
 public:
  PlyAsciiSource(const std::string& path, const char* begin, const char* end, size_t first_line)
      : path_(path), p_(begin), end_(end), line_(first_line) {}

  size_t remaining() const { return static_cast<size_t>(end_ - p_); }

  bool readFloat(PlyType t, float* out) {
    std::string_view tok;
    if (!token(&tok)) return false;
    if (t == PlyType::kFloat32) {
      if (parseFloat(tok, out)) return true;
    } else if (t == PlyType::kFloat64) {
      double d = 0;
      if (parseDouble(tok, &d)) {
        *out = toFloat(d);
        return true;
      }
    } else {
      int64_t v = 0;
      if (parseInt(tok, &v)) {
        *out = static_cast<float>(v);
        return true;
      }
    }
    bad_ = "malformed number " + quote(tok);
    return false;
  }

  bool readInt(PlyType t, int64_t* out) {
    std::string_view tok;
    if (!token(&tok)) return false;
    if (plyIsFloat(t)) {
      double d = 0;
      if (parseDouble(tok, &d) && integralValue(d, out)) return true;
    } else if (parseInt(tok, out)) {
      return true;
    }
    bad_ = "malformed integer " + quote(tok);
    return false;
  }

  bool skip(PlyType, uint64_t n) {
    std::string_view tok;
    for (uint64_t i = 0; i < n; ++i) {
      if (!token(&tok)) return false;
    }
    return true;
  }

  [[noreturn]] void failIn(const std::string& context) const {
    if (eof_) failAt(path_, line_, "file ends inside " + context);
    failAt(path_, line_, bad_ + " in " + context);
  }

 private:
  bool token(std::string_view* tok) {
    while (p_ < end_) {
      char c = *p_;
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (isBlank(c)) {
        ++p_;
      } else {
        break;
      }
    }
    if (p_ == end_) {
      eof_ = true;
      return false;
    }
    const char* b = p_;
    while (p_ < end_ && *p_ != '\n' && !isBlank(*p_)) ++p_;
    *tok = std::string_view(b, static_cast<size_t>(p_ - b));
    return true;
  }

  const std::string& path_;
  const char* p_;
  const char* end_;
  size_t line_;
  bool eof_ = false;
  std::string bad_;
};

std::string itemContext(const PlyElement& e, uint64_t i, const PlyProperty& p) {
  return "element '" + e.name + "' (item " + std::to_string(i) + " of " + std::to_string(e.count) +
         ", property '" + p.name + "')";
}

// Reads every element of the data section from `src` (binary or ASCII).
template <typename Source>
void readPlyData(const std::string& path, const std::vector<PlyElement>& elements,
                 uint64_t vertex_count, Source& src, Mesh* mesh, ReadReport* report) {
  std::vector<float>& pos = mesh->positions;
  std::vector<uint32_t>& idx = mesh->indices;
  std::vector<uint32_t> poly;
  bool seen_vertex = false, seen_face = false;
  for (const PlyElement& e : elements) {
    const size_t n_props = e.props.size();
    if (e.name == "vertex" && !seen_vertex) {
      seen_vertex = true;
      std::vector<int> axis(n_props, -1);
      for (size_t j = 0; j < n_props; ++j) {
        const std::string& n = e.props[j].name;
        if (n == "x") axis[j] = 0;
        if (n == "y") axis[j] = 1;
        if (n == "z") axis[j] = 2;
      }
      // Every property takes at least one byte (binary) or one character (ASCII).
      pos.reserve(3 * boundedReserve(e.count, src.remaining(), n_props));
      for (uint64_t i = 0; i < e.count; ++i) {
        float xyz[3] = {0, 0, 0};
        for (size_t j = 0; j < n_props; ++j) {
          const PlyProperty& p = e.props[j];
          if (p.list) {
            int64_t n = 0;
            if (!src.readInt(p.count_type, &n)) src.failIn(itemContext(e, i, p));
            if (n < 0) fail(path, "negative list size in " + itemContext(e, i, p));
            if (!src.skip(p.type, static_cast<uint64_t>(n))) src.failIn(itemContext(e, i, p));
          } else if (axis[j] >= 0) {
            if (!src.readFloat(p.type, &xyz[axis[j]])) src.failIn(itemContext(e, i, p));
          } else if (!src.skip(p.type, 1)) {
            src.failIn(itemContext(e, i, p));
          }
        }
        pos.insert(pos.end(), xyz, xyz + 3);
      }
    } else if (e.name == "face" && !seen_face) {
      seen_face = true;
      size_t list_prop = n_props;
      for (size_t j = 0; j < n_props; ++j) {
        if (e.props[j].name == "vertex_indices" || e.props[j].name == "vertex_index") {
          list_prop = j;
          break;
        }
      }
      idx.reserve(3 * boundedReserve(e.count, src.remaining(), 4));
      for (uint64_t i = 0; i < e.count; ++i) {
        for (size_t j = 0; j < n_props; ++j) {
          const PlyProperty& p = e.props[j];
          if (j == list_prop) {
            int64_t n = 0;
            if (!src.readInt(p.count_type, &n)) src.failIn(itemContext(e, i, p));
            if (n < 3) {
              fail(path, "face " + std::to_string(i) + " has " + std::to_string(n) +
                             " vertices (at least 3 needed)");
            }
            poly.clear();
            for (int64_t k = 0; k < n; ++k) {
              int64_t v = 0;
              if (!src.readInt(p.type, &v)) src.failIn(itemContext(e, i, p));
              if (v < 0 || static_cast<uint64_t>(v) >= vertex_count) {
                fail(path, "face " + std::to_string(i) + ": vertex index " + std::to_string(v) +
                               " out of range (" + std::to_string(vertex_count) + " vertices)");
              }
              poly.push_back(static_cast<uint32_t>(v));
            }
            ++report->faces;
            if (poly.size() > 3) ++report->polygons;
            appendFan(poly, &idx);
          } else if (p.list) {
            int64_t n = 0;
            if (!src.readInt(p.count_type, &n)) src.failIn(itemContext(e, i, p));
            if (n < 0) fail(path, "negative list size in " + itemContext(e, i, p));
            if (!src.skip(p.type, static_cast<uint64_t>(n))) src.failIn(itemContext(e, i, p));
          } else if (!src.skip(p.type, 1)) {
            src.failIn(itemContext(e, i, p));
          }
        }
      }
    } else {
      // An element we do not use: skipped, lists included.
      bool all_scalar = true;
      size_t stride = 0;
      for (const PlyProperty& p : e.props) {
        all_scalar = all_scalar && !p.list;
        stride += plySize(p.type);
      }
      if constexpr (std::is_same_v<Source, PlyBinarySource>) {
        if (all_scalar) {
          if (!src.skipRecords(e.count, stride)) {
            src.failIn("element '" + e.name + "' (" + std::to_string(e.count) + " items)");
          }
          continue;
        }
      }
      for (uint64_t i = 0; i < e.count; ++i) {
        for (const PlyProperty& p : e.props) {
          if (p.list) {
            int64_t n = 0;
            if (!src.readInt(p.count_type, &n)) src.failIn(itemContext(e, i, p));
            if (n < 0) fail(path, "negative list size in " + itemContext(e, i, p));
            if (!src.skip(p.type, static_cast<uint64_t>(n))) src.failIn(itemContext(e, i, p));
          } else if (!src.skip(p.type, 1)) {
            src.failIn(itemContext(e, i, p));
          }
        }
        if (e.props.empty()) break;  // nothing to read, however large the count
      }
    }
  }
}

void readPly(const std::string& path, std::string_view data, Mesh* mesh, ReadReport* report) {
  // ---- header
  LineReader lines(data);
  std::string_view line;
  auto headerLine = [&](Tokens* tokens, std::string_view* key) {
    while (true) {
      if (!lines.next(&line)) fail(path, "header ends without 'end_header'");
      *tokens = Tokens(line);
      if (tokens->next(key)) return;
    }
  };
  Tokens tokens;
  std::string_view key;
  if (!lines.next(&line) || Tokens(line).next(&key) == false || key != "ply") {
    fail(path, "not a PLY file (no 'ply' magic on the first line)");
  }
  PlyFormat format = PlyFormat::kAscii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  while (true) {
    headerLine(&tokens, &key);
    const size_t ln = lines.line();
    if (key == "end_header") break;
    if (key == "comment" || key == "obj_info") continue;
    std::string_view a, b, c, d;
    if (key == "format") {
      if (!tokens.next(&a) || !tokens.next(&b)) failAt(path, ln, "malformed format line");
      if (a == "ascii") {
        format = PlyFormat::kAscii;
      } else if (a == "binary_little_endian") {
        format = PlyFormat::kBinaryLittle;
      } else if (a == "binary_big_endian") {
        format = PlyFormat::kBinaryBig;
      } else {
        failAt(path, ln, "unknown PLY format " + quote(a));
      }
      if (b != "1.0" && b != "1") failAt(path, ln, "unsupported PLY version " + quote(b));
      have_format = true;
    } else if (key == "element") {
      int64_t count = 0;
      if (!tokens.next(&a) || !tokens.next(&b)) failAt(path, ln, "malformed element line");
      if (!parseInt(b, &count) || count < 0) failAt(path, ln, "malformed element count " + quote(b));
      PlyElement e;
      e.name = std::string(a);
      e.count = static_cast<uint64_t>(count);
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) failAt(path, ln, "property before any element");
      PlyProperty p;
      if (!tokens.next(&a)) failAt(path, ln, "malformed property line");
      if (a == "list") {
        if (!tokens.next(&b) || !tokens.next(&c) || !tokens.next(&d)) {
          failAt(path, ln, "malformed list property line");
        }
        p.list = true;
        if (!plyTypeFromName(b, &p.count_type)) failAt(path, ln, "unknown PLY type " + quote(b));
        if (!plyTypeFromName(c, &p.type)) failAt(path, ln, "unknown PLY type " + quote(c));
        p.name = std::string(d);
      } else {
        if (!tokens.next(&b)) failAt(path, ln, "malformed property line");
        if (!plyTypeFromName(a, &p.type)) failAt(path, ln, "unknown PLY type " + quote(a));
        p.name = std::string(b);
      }
      elements.back().props.push_back(std::move(p));
    } else {
      failAt(path, ln, "unknown PLY header line " + quote(key));
    }
  }
  if (!have_format) fail(path, "PLY header has no format line");
  const size_t data_first_line = lines.line() + 1;
  // The data starts right after the newline that ends "end_header".
  const char* header_end = line.data() + line.size();
  if (header_end < data.data() + data.size()) ++header_end;  // the '\n'
  const size_t offset = static_cast<size_t>(header_end - data.data());

  // ---- what we need from the elements
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex" && !vertex) vertex = &e;
    if (e.name == "face" && !face) face = &e;
  }
  if (!vertex) fail(path, "PLY header has no 'vertex' element");
  if (vertex->count > kMaxVertices) fail(path, "too many vertices (" + std::to_string(vertex->count) + ")");
  for (const char* axis : {"x", "y", "z"}) {
    bool found = false;
    for (const PlyProperty& p : vertex->props) {
      if (p.name == axis) {
        if (p.list) fail(path, std::string("vertex property '") + axis + "' is a list");
        found = true;
      }
    }
    if (!found) fail(path, std::string("vertex element has no property '") + axis + "'");
  }
  if (face) {
    const PlyProperty* list = nullptr;
    for (const PlyProperty& p : face->props) {
      if (p.name == "vertex_indices" || p.name == "vertex_index") {
        list = &p;
        break;
      }
    }
    if (!list) fail(path, "face element has no 'vertex_indices' list");
    if (!list->list) fail(path, "face property '" + list->name + "' is not a list");
  }

  // ---- data
  if (format == PlyFormat::kAscii) {
    PlyAsciiSource src(path, data.data() + offset, data.data() + data.size(), data_first_line);
    readPlyData(path, elements, vertex->count, src, mesh, report);
    report->format = "PLY ascii";
  } else {
    const uint8_t* base = reinterpret_cast<const uint8_t*>(data.data());
    PlyBinarySource src(path, base + offset, base + data.size(), format == PlyFormat::kBinaryBig);
    readPlyData(path, elements, vertex->count, src, mesh, report);
    report->format =
        format == PlyFormat::kBinaryBig ? "PLY binary_big_endian" : "PLY binary_little_endian";
  }
}

// ------------------------------------------------------------------------------------------
// STL

// Welds corners with identical positions into vertices numbered in first-seen order.
// Positions compare as floats (so 0 and -0 meet); NaNs meet when their bits are equal.
class Welder {
 public:
  Welder(Mesh* mesh, size_t corners) : mesh_(mesh) {
    size_t cap = 16;
    while (cap < 2 * corners + 16) cap *= 2;
    table_.assign(cap, kEmpty);
    mesh_->positions.reserve(3 * (corners / 6 + 16));  // a closed mesh has ~corners/6 vertices
    mesh_->indices.reserve(corners);
  }

  void add(const float xyz[3]) {
    uint32_t key[3];
    for (int i = 0; i < 3; ++i) key[i] = canonical(xyz[i]);
    size_t mask = table_.size() - 1;
    size_t h = hash(key) & mask;
    while (true) {
      uint32_t v = table_[h];
      if (v == kEmpty) break;
      const float* p = &mesh_->positions[3 * size_t(v)];
      if (canonical(p[0]) == key[0] && canonical(p[1]) == key[1] && canonical(p[2]) == key[2]) {
        mesh_->indices.push_back(v);
        ++welded_;
        return;
      }
      h = (h + 1) & mask;
    }
    uint32_t v = static_cast<uint32_t>(mesh_->positions.size() / 3);
    table_[h] = v;
    mesh_->positions.insert(mesh_->positions.end(), xyz, xyz + 3);
    mesh_->indices.push_back(v);
  }

  size_t welded() const { return welded_; }

 private:
  static constexpr uint32_t kEmpty = 0xffffffffu;
  static uint32_t canonical(float f) {
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    return bits == 0x80000000u ? 0u : bits;
  }
  static size_t hash(const uint32_t k[3]) {
    uint64_t h = k[0] * 0x9E3779B97F4A7C15ull;
    h ^= (h >> 29) + k[1] * 0xC2B2AE3D27D4EB4Full;
    h ^= (h >> 31) + k[2] * 0x165667B19E3779F9ull;
    h ^= h >> 32;
    return static_cast<size_t>(h);
  }

  Mesh* mesh_;
  std::vector<uint32_t> table_;
  size_t welded_ = 0;
};

float loadFloatLE(const uint8_t* p) {
  uint32_t bits = uint32_t(p[3]) << 24 | uint32_t(p[2]) << 16 | uint32_t(p[1]) << 8 | uint32_t(p[0]);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

void readBinaryStl(std::string_view data, uint64_t count, Mesh* mesh, ReadReport* report) {
  const uint8_t* p = reinterpret_cast<const uint8_t*>(data.data()) + 84;
  Welder welder(mesh, static_cast<size_t>(3 * count));
  for (uint64_t t = 0; t < count; ++t, p += 50) {
    for (int c = 0; c < 3; ++c) {
      float xyz[3];
      for (int i = 0; i < 3; ++i) xyz[i] = loadFloatLE(p + 12 + 12 * c + 4 * i);
      welder.add(xyz);
    }
  }
  report->faces = static_cast<size_t>(count);
  report->welded = welder.welded();
  report->format = "STL binary";
}

void readAsciiStl(const std::string& path, std::string_view text, Mesh* mesh, ReadReport* report) {
  // Corners are collected first (with their facet sizes) so the welder can be sized.
  std::vector<float> corners;
  std::vector<uint32_t> facet_sizes;
  LineReader lines(text);
  std::string_view line, key, t;
  bool in_solid = false, in_facet = false, in_loop = false;
  size_t loop_corners = 0;
  size_t open_line = 0;
  while (lines.next(&line)) {
    Tokens tokens(line);
    if (!tokens.next(&key)) continue;
    const size_t ln = lines.line();
    if (key == "solid") {
      if (in_solid) failAt(path, ln, "'solid' inside a solid");
      in_solid = true;
      open_line = ln;
    } else if (key == "endsolid") {
      if (!in_solid || in_facet) failAt(path, ln, "unexpected 'endsolid'");
      in_solid = false;
    } else if (key == "facet") {
      if (!in_solid || in_facet) failAt(path, ln, "unexpected 'facet'");
      in_facet = true;
      open_line = ln;
      // "normal nx ny nz": checked for syntax, then ignored.
      if (tokens.next(&t)) {
        if (t != "normal") failAt(path, ln, "expected 'normal' after 'facet', found " + quote(t));
        for (int i = 0; i < 3; ++i) {
          float ignored;
          if (!tokens.next(&t)) failAt(path, ln, "facet normal needs 3 numbers");
          if (!parseFloat(t, &ignored)) failAt(path, ln, "malformed number " + quote(t));
        }
      }
    } else if (key == "outer") {
      if (!in_facet || in_loop) failAt(path, ln, "unexpected 'outer loop'");
      if (!tokens.next(&t) || t != "loop") failAt(path, ln, "expected 'outer loop'");
      in_loop = true;
      loop_corners = 0;
    } else if (key == "vertex") {
      if (!in_loop) failAt(path, ln, "'vertex' outside an 'outer loop'");
      for (int i = 0; i < 3; ++i) {
        float v;
        if (!tokens.next(&t)) failAt(path, ln, "vertex needs 3 coordinates");
        if (!parseFloat(t, &v)) failAt(path, ln, "malformed number " + quote(t));
        corners.push_back(v);
      }
      ++loop_corners;
    } else if (key == "endloop") {
      if (!in_loop) failAt(path, ln, "unexpected 'endloop'");
      if (loop_corners < 3) {
        failAt(path, ln,
               "facet with " + std::to_string(loop_corners) + " vertices (at least 3 needed)");
      }
      if (loop_corners > kMaxVertices) failAt(path, ln, "facet too large");
      facet_sizes.push_back(static_cast<uint32_t>(loop_corners));
      in_loop = false;
    } else if (key == "endfacet") {
      if (!in_facet || in_loop) failAt(path, ln, "unexpected 'endfacet'");
      in_facet = false;
    } else {
      failAt(path, ln, "unexpected " + quote(key) + " in ASCII STL");
    }
  }
  if (in_solid) {
    failAt(path, lines.line(),
           std::string("file ends inside ") + (in_facet ? "the facet" : "the solid") +
               " opened on line " + std::to_string(open_line));
  }
  Welder welder(mesh, corners.size() / 3);
  size_t c = 0;
  std::vector<uint32_t> poly;
  std::vector<uint32_t> all;  // welded corner indices
  for (uint32_t n : facet_sizes) {
    for (uint32_t k = 0; k < n; ++k, ++c) welder.add(&corners[3 * c]);
  }
  all.swap(mesh->indices);
  mesh->indices.clear();
  mesh->indices.reserve(all.size());
  size_t at = 0;
  for (uint32_t n : facet_sizes) {
    poly.assign(all.begin() + static_cast<std::ptrdiff_t>(at),
                all.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
    appendFan(poly, &mesh->indices);
    if (n > 3) ++report->polygons;
  }
  report->faces = facet_sizes.size();
  report->welded = welder.welded();
  report->format = "STL ascii";
}

void readStl(const std::string& path, std::string_view data, Mesh* mesh, ReadReport* report) {
  const size_t size = data.size();
  uint64_t count = 0;
  if (size >= 84) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(data.data()) + 80;
    count = uint64_t(p[0]) | uint64_t(p[1]) << 8 | uint64_t(p[2]) << 16 | uint64_t(p[3]) << 24;
    if (84 + 50 * count == size) {  // even a header starting with "solid" counts as binary then
      readBinaryStl(data, count, mesh, report);
      return;
    }
  }
  // ASCII if it starts with "solid" (after blanks) and has no NUL byte near the start (binary
  // headers may start with "solid" too, but their counts and floats hold zero bytes).
  size_t i = 0;
  while (i < size && (isBlank(data[i]) || data[i] == '\n')) ++i;
  const bool has_nul = std::memchr(data.data(), 0, std::min<size_t>(size, 4096)) != nullptr;
  if (data.substr(i, 5) == "solid" && !has_nul) {
    readAsciiStl(path, data, mesh, report);
    return;
  }
  if (size < 84) {
    fail(path, "too short for a binary STL (" + std::to_string(size) +
                   " bytes, 84 needed) and not an ASCII STL (no 'solid')");
  }
  fail(path, "binary STL header announces " + std::to_string(count) + " triangles (" +
                 std::to_string(84 + 50 * count) + " bytes) but the file has " +
                 std::to_string(size) + " bytes" + (84 + 50 * count > size ? " (truncated)" : ""));
}

// ------------------------------------------------------------------------------------------
// Writers

void appendFloat(std::string* out, float f) {
  char buf[48];
  auto r = std::to_chars(buf, buf + sizeof buf, f, std::chars_format::general, 9);  // %.9g
  out->append(buf, r.ptr);
}

void appendUint(std::string* out, uint64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

// The text writers' body lines: one "PREFIXx y z" line a vertex, one "PREFIXa b c" line a
// triangle with the indices counted from `first_index` (1 for OBJ, 0 for OFF).
void appendVertexLines(const Mesh& mesh, const char* prefix, std::string* out) {
  for (size_t v = 0; v < mesh.vertexCount(); ++v) {
    *out += prefix;
    appendFloat(out, mesh.positions[3 * v]);
    *out += ' ';
    appendFloat(out, mesh.positions[3 * v + 1]);
    *out += ' ';
    appendFloat(out, mesh.positions[3 * v + 2]);
    *out += '\n';
  }
}

void appendTriangleLines(const Mesh& mesh, const char* prefix, uint64_t first_index, std::string* out) {
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    *out += prefix;
    appendUint(out, uint64_t(mesh.indices[3 * t]) + first_index);
    *out += ' ';
    appendUint(out, uint64_t(mesh.indices[3 * t + 1]) + first_index);
    *out += ' ';
    appendUint(out, uint64_t(mesh.indices[3 * t + 2]) + first_index);
    *out += '\n';
  }
}

void formatObj(const Mesh& mesh, std::string* out) {
  out->reserve(mesh.positions.size() * 14 + mesh.indices.size() * 8 + 64);
  *out += "# wavemesh: ";
  appendUint(out, mesh.vertexCount());
  *out += " vertices, ";
  appendUint(out, mesh.triangleCount());
  *out += " triangles\n";
  appendVertexLines(mesh, "v ", out);
  appendTriangleLines(mesh, "f ", 1, out);
}

void formatOff(const Mesh& mesh, std::string* out) {
  out->reserve(mesh.positions.size() * 14 + mesh.indices.size() * 8 + 64);
  *out += "OFF\n";
  appendUint(out, mesh.vertexCount());
  *out += ' ';
  appendUint(out, mesh.triangleCount());
  *out += " 0\n";
  appendVertexLines(mesh, "", out);
  appendTriangleLines(mesh, "3 ", 0, out);
}

void appendLE32(std::string* out, uint32_t v) {
  char b[4] = {static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff),
               static_cast<char>((v >> 16) & 0xff), static_cast<char>((v >> 24) & 0xff)};
  out->append(b, 4);
}

bool formatPly(const Mesh& mesh, std::string* out, std::string* problem) {
  if (mesh.vertexCount() > uint64_t(std::numeric_limits<int32_t>::max())) {
    *problem = "too many vertices for PLY int indices";
    return false;
  }
  *out += "ply\nformat binary_little_endian 1.0\ncomment written by wavemesh\nelement vertex ";
  appendUint(out, mesh.vertexCount());
  *out += "\nproperty float x\nproperty float y\nproperty float z\nelement face ";
  appendUint(out, mesh.triangleCount());
  *out += "\nproperty list uchar int vertex_indices\nend_header\n";
  out->reserve(out->size() + mesh.positions.size() * 4 + mesh.triangleCount() * 13);
  for (float f : mesh.positions) {
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    appendLE32(out, bits);
  }
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    *out += '\x03';
    for (int k = 0; k < 3; ++k) appendLE32(out, mesh.indices[3 * t + k]);
  }
  return true;
}

std::string errnoText(int e) { return std::strerror(e); }

// A fresh pseudo-random number for temporary file names (safe to call from any thread).
uint64_t randomSuffix() {
  static std::atomic<uint64_t> counter{0};
  static const uint64_t seed = [] {
    std::random_device rd;
    return (uint64_t(rd()) << 32) ^ rd() ^ (uint64_t(::getpid()) << 16);
  }();
  uint64_t x = seed + (counter.fetch_add(1) + 1) * 0x9E3779B97F4A7C15ull;
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 29;
  return x;
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Public functions

bool canReadMesh(const std::string& path) {
  std::string ext = lowerExtension(path);
  return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
}

bool canWriteMesh(const std::string& path) {
  std::string ext = lowerExtension(path);
  return ext == ".obj" || ext == ".off" || ext == ".ply";
}

bool readFile(const std::string& path, std::string* data, std::string* error) {
  data->clear();
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    *error = path + ": cannot open: " + errnoText(errno);
    return false;
  }
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    *error = path + ": cannot stat: " + errnoText(errno);
    ::close(fd);
    return false;
  }
  if (S_ISDIR(st.st_mode)) {
    *error = path + ": is a directory";
    ::close(fd);
    return false;
  }
  try {
    size_t used = 0;
    size_t cap = S_ISREG(st.st_mode) ? static_cast<size_t>(st.st_size) + 1 : size_t(1) << 16;
    data->resize(cap);
    while (true) {
      if (used == data->size()) data->resize(data->size() * 2);
      ssize_t n = ::read(fd, &(*data)[used], data->size() - used);
      if (n < 0) {
        if (errno == EINTR) continue;
        *error = path + ": read failed: " + errnoText(errno);
        ::close(fd);
        data->clear();
        return false;
      }
      if (n == 0) break;
      used += static_cast<size_t>(n);
    }
    data->resize(used);
  } catch (const std::bad_alloc&) {
    ::close(fd);
    data->clear();
    *error = path + ": not enough memory to read the file";
    return false;
  } catch (const std::length_error&) {
    ::close(fd);
    data->clear();
    *error = path + ": file too large";
    return false;
  }
  ::close(fd);
  return true;
}

bool writeFileAtomic(const std::string& path, const void* data, size_t size, std::string* error) {
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
    char suffix[24];
    std::snprintf(suffix, sizeof suffix, ".tmp-%08x", static_cast<unsigned>(randomSuffix()));
    tmp = path + suffix;
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    *error = path + ": cannot create a temporary file beside it: " + errnoText(errno);
    return false;
  }
  const char* p = static_cast<const char*>(data);
  size_t left = size;
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error = path + ": write failed: " + errnoText(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      return false;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::close(fd) != 0) {
    *error = path + ": write failed: " + errnoText(errno);
    ::unlink(tmp.c_str());
    return false;
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = path + ": cannot rename the temporary file into place: " + errnoText(errno);
    ::unlink(tmp.c_str());
    return false;
  }
  return true;
}

bool readMesh(const std::string& path, wavemesh::Mesh* mesh, std::string* error,
              ReadReport* report) {
  mesh->positions.clear();
  mesh->indices.clear();
  if (report) *report = ReadReport();
  if (!canReadMesh(path)) {
    *error = path + ": unknown mesh format '" + lowerExtension(path) + "' (expected .obj, .off, .ply or .stl)";
    return false;
  }
  std::string data;
  if (!readFile(path, &data, error)) return false;
  return parseMesh(path, data, mesh, error, report);
}

bool parseMesh(const std::string& path, std::string_view data, wavemesh::Mesh* mesh, std::string* error,
               ReadReport* report) {
  mesh->positions.clear();
  mesh->indices.clear();
  ReadReport local_report;
  ReadReport* rep = report ? report : &local_report;
  *rep = ReadReport();
  const std::string ext = lowerExtension(path);
  if (!canReadMesh(path)) {
    *error = path + ": unknown mesh format '" + ext + "' (expected .obj, .off, .ply or .stl)";
    return false;
  }
  Mesh result;
  try {
    if (ext == ".obj") {
      readObj(path, data, &result, rep);
    } else if (ext == ".off") {
      readOff(path, data, &result, rep);
    } else if (ext == ".ply") {
      readPly(path, data, &result, rep);
    } else {
      readStl(path, data, &result, rep);
    }
  } catch (const ParseError& e) {
    *error = e.message;
    *rep = ReadReport();
    return false;
  } catch (const std::bad_alloc&) {
    *error = path + ": not enough memory for the mesh";
    *rep = ReadReport();
    return false;
  } catch (const std::length_error&) {
    *error = path + ": mesh too large";
    *rep = ReadReport();
    return false;
  }
  result.positions.shrink_to_fit();
  result.indices.shrink_to_fit();
  *mesh = std::move(result);
  return true;
}

bool readMesh(const std::string& path, wavemesh::Mesh* mesh, std::string* error) {
  return readMesh(path, mesh, error, nullptr);
}

bool writeMesh(const std::string& path, const wavemesh::Mesh& mesh, std::string* error) {
  const std::string ext = lowerExtension(path);
  if (!canWriteMesh(path)) {
    *error = path + ": cannot write mesh format '" + ext + "' (expected .obj, .off or .ply)";
    return false;
  }
  if (mesh.positions.size() % 3 != 0 || mesh.indices.size() % 3 != 0) {
    *error = path + ": malformed mesh (positions or indices not a multiple of 3)";
    return false;
  }
  const size_t nv = mesh.vertexCount();
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= nv) {
      *error = path + ": triangle " + std::to_string(i / 3) + " has vertex index " +
               std::to_string(mesh.indices[i]) + " out of range (" + std::to_string(nv) +
               " vertices)";
      return false;
    }
  }
  std::string out;
  try {
    if (ext == ".obj") {
      formatObj(mesh, &out);
    } else if (ext == ".off") {
      formatOff(mesh, &out);
    } else {
      std::string problem;
      if (!formatPly(mesh, &out, &problem)) {
        *error = path + ": " + problem;
        return false;
      }
    }
  } catch (const std::bad_alloc&) {
    *error = path + ": not enough memory to format the mesh";
    return false;
  }
  return writeFileAtomic(path, out.data(), out.size(), error);
}

}  // namespace meshio
