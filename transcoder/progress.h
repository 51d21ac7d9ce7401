// A progress indicator on stderr for gltf-transcode: "\rencoding 42%" (one file) or
// "\rfiles 3/10" (batch), shown only when stderr is a terminal and only once the work has
// run for about a second, so that quick runs and redirected output never see it.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

namespace transcode {

class ProgressLine {
 public:
  // `label` starts the line ("encoding"); `enabled` false (e.g. --quiet) shows nothing.
  ProgressLine(std::string label, bool enabled);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // Whether stderr is a terminal.
  static bool stderrIsTerminal();

  // A callback for EncodeOptions::progress (fraction 0..1), or an empty function when the
  // line is disabled. The callback is valid while this object lives.
  std::function<void(double)> callback();

  void fraction(double f);                      // "label 42%"
  void count(size_t done, size_t total);        // "label 3/10 (30%)"
  // Erases the line (before other output goes to the terminal); the next update redraws it.
  void clear();

 private:
  void show(const std::string& text);

  std::string label_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
  std::string last_;   // text of the last update
  size_t shown_ = 0;   // width of the text on screen, 0 when nothing is shown
};

}  // namespace transcode
