#include "core/threads.h"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>

#include <tbb/info.h>
#include <tbb/task_arena.h>

namespace vkm {
namespace {
uint32_t gThreads = 0;
}

void setThreadCount(uint32_t n) {
  gThreads = n;
  if (n) setenv("LP_NUM_THREADS", std::to_string(n).c_str(), 1);
}

void inHostThreads(const std::function<void()>& work) {
  static tbb::task_arena arena(
      static_cast<int>(std::min<uint32_t>(threadCount(), static_cast<uint32_t>(tbb::info::default_concurrency()))));
  arena.execute(work);
}

uint32_t threadCount() {
  if (gThreads) return gThreads;
  if (const char* env = std::getenv("LP_NUM_THREADS"); env && *env) {
    long n = std::strtol(env, nullptr, 10);
    if (n > 0) return static_cast<uint32_t>(n);
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace vkm
