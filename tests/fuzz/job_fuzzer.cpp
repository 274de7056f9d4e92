// libFuzzer target: batch job files (renders, animations, keyframes, output patterns). Every input
// expands to frames or fails with vkm::Error; a crash, another exception or a hang is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "batch/job.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    vkm::JobDesc job = vkm::parseJob(text, VKMARCH_FUZZ_DIR "/job.json");
    (void)job;
  } catch (const vkm::Error&) {
  }
  return 0;
}
