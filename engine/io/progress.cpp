#include "io/progress.h"

#include <unistd.h>

#include <cstdio>

namespace vkm {

bool Progress::stderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, uint64_t total, bool enabled)
    : label_(std::move(label)), total_(total == 0 ? 1 : total), enabled_(enabled && stderrIsTerminal()) {}

Progress::~Progress() { finish(); }

void Progress::update(uint64_t done, const std::string& note) {
  if (!enabled_) return;
  if (!note.empty()) note_ = note;
  double now = watch_.ms();
  if (now < 1000.0 || (now - lastDrawMs_ < 100.0 && done < total_)) return;
  lastDrawMs_ = now;
  shown_ = true;
  double fraction = static_cast<double>(done) / static_cast<double>(total_);
  constexpr int kWidth = 30;
  int filled = static_cast<int>(fraction * kWidth);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '-';
  bar[kWidth] = '\0';
  double eta = fraction > 0 ? now * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "\r%s [%s] %3.0f%%  %.1fs  ETA %.1fs%s%s ", label_.c_str(), bar, fraction * 100.0, now / 1000.0,
               eta / 1000.0, note_.empty() ? "" : "  ", note_.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (shown_) {
    update(total_);
    std::fprintf(stderr, "\n");
    shown_ = false;
  }
  enabled_ = false;
}

std::function<void(uint64_t, uint64_t, const std::string&)> Progress::bar(std::string label, bool enabled) {
  if (!enabled) return {};
  // One bar a render: made at its first report, finished at its last.
  auto current = std::make_shared<std::unique_ptr<Progress>>();
  return [current, label](uint64_t done, uint64_t total, const std::string& note) {
    if (!*current) *current = std::make_unique<Progress>(label, total, true);
    (*current)->update(done, note);
    if (done >= total) current->reset();
  };
}

}  // namespace vkm
