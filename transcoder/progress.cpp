#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace transcode {

namespace {
constexpr std::chrono::milliseconds kDelay(1000);  // quicker work shows no progress at all

int percentOf(double f) {
  if (!(f > 0)) return 0;  // NaN too
  if (f >= 1) return 100;
  return static_cast<int>(f * 100.0);
}
}  // namespace

ProgressLine::ProgressLine(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled && stderrIsTerminal()), start_(std::chrono::steady_clock::now()) {}

ProgressLine::~ProgressLine() { clear(); }

bool ProgressLine::stderrIsTerminal() { return ::isatty(2) == 1; }

std::function<void(double)> ProgressLine::callback() {
  if (!enabled_) return {};
  return [this](double f) { fraction(f); };
}

void ProgressLine::fraction(double f) { show(label_ + " " + std::to_string(percentOf(f)) + "%"); }

void ProgressLine::count(size_t done, size_t total) {
  const double f = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  show(label_ + " " + std::to_string(done) + "/" + std::to_string(total) + " (" + std::to_string(percentOf(f)) + "%)");
}

void ProgressLine::show(const std::string& text) {
  if (!enabled_) return;
  if (text == last_ && shown_) return;
  last_ = text;
  if (std::chrono::steady_clock::now() - start_ < kDelay) return;
  const size_t pad = shown_ > text.size() ? shown_ - text.size() : 0;
  std::fprintf(stderr, "\r%s%*s", text.c_str(), static_cast<int>(pad), "");
  std::fflush(stderr);
  shown_ = text.size() + pad;
}

void ProgressLine::clear() {
  if (!shown_) return;
  std::fprintf(stderr, "\r%*s\r", static_cast<int>(shown_), "");
  std::fflush(stderr);
  shown_ = 0;
}

}  // namespace transcode
