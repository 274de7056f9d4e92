#include "core/cpu_vector_width.h"

#include <cstdlib>
#include <system_error>
#include <string>

namespace vkm {
namespace {
uint32_t gBits = 0;
}

bool narrowerThanNative() {
#if defined(__x86_64__) || defined(__i386__)
  return __builtin_cpu_supports("avx");
#else
  return false;  // lavapipe's vectors are 128 bits on other CPUs
#endif
}

bool gpuDeviceNodesPresent() {
  std::error_code ec;
  if (std::filesystem::exists("/dev/nvidia0", ec) || std::filesystem::exists("/dev/dxg", ec)) return true;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/dri", ec))
    if (entry.path().filename().string().rfind("renderD", 0) == 0) return true;
  return false;
}

void setCpuVectorWidth(uint32_t bits, const std::filesystem::path& cacheFolder) {
  gBits = bits;
  if (bits == 0) return;
  const std::string width = std::to_string(bits);
  setenv("LP_NATIVE_VECTOR_WIDTH", width.c_str(), 1);
  if (const char* disabled = std::getenv("MESA_SHADER_CACHE_DISABLE"); disabled && std::string(disabled) == "true") return;
  std::filesystem::path mesa;
  if (const char* dir = std::getenv("MESA_SHADER_CACHE_DIR"); dir && *dir)
    mesa = std::filesystem::path(dir) / ("vkmarch-w" + width);
  else if (!cacheFolder.empty())
    mesa = cacheFolder / ("mesa-w" + width);
  else
    return;  // no folder of vkmarch's: then XDG_CACHE_HOME and HOME are unset too, and Mesa keeps no cache
  setenv("MESA_SHADER_CACHE_DIR", mesa.c_str(), 1);
}

uint32_t cpuVectorWidth() { return gBits; }

}  // namespace vkm
