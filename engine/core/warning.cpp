#include "core/warning.h"

#include <cstdio>
#include <mutex>

namespace vkm {
namespace {

std::mutex gMutex;
WarningSink gSink;

}  // namespace

WarningSink setWarningSink(WarningSink sink) {
  std::lock_guard lock(gMutex);
  std::swap(gSink, sink);
  return sink;
}

void warn(const std::string& message) {
  std::lock_guard lock(gMutex);
  if (gSink) {
    gSink(message);
    return;
  }
  std::fprintf(stderr, "vkmarch: warning: %s\n", message.c_str());
}

}  // namespace vkm
