#pragma once
// A progress bar on stderr for long work. It appears only on a terminal and only once the work has
// taken more than a second; otherwise it prints nothing.
#include <cstdint>
#include <string>

#include "core/timer.h"

namespace vkm {

class Progress {
 public:
  Progress(std::string label, uint64_t total, bool enabled);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // `note`: what the work has reached (e.g. "sample 2/4"), shown after the bar.
  void update(uint64_t done, const std::string& note = "");
  void finish();

  static bool stderrIsTerminal();

 private:
  std::string label_;
  uint64_t total_;
  bool enabled_;
  bool shown_ = false;
  double lastDrawMs_ = -1e9;
  std::string note_;
  Stopwatch watch_;
};

}  // namespace vkm
