#pragma once
// A progress bar on stderr for long work. It appears only on a terminal and only once the work has
// taken more than a second; otherwise it prints nothing.
#include <cstdint>
#include <functional>
#include <memory>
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

  // A RenderSettings::progress that draws this bar (labelled `label`, when `enabled`) for each
  // render it is told about.
  static std::function<void(uint64_t done, uint64_t total, const std::string& note)> bar(std::string label, bool enabled);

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
