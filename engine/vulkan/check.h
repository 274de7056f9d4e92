#pragma once
// Every VkResult goes through vkCheck: on failure it throws an Error naming the call, the source
// location and the result. It never compiles out.
#include <vulkan/vulkan.h>

#include <string>

namespace vkm {

const char* vkResultName(VkResult result);

void vkCheckFailed(VkResult result, const char* call, const char* file, int line);

inline void vkCheck(VkResult result, const char* call, const char* file, int line) {
  if (result != VK_SUCCESS) vkCheckFailed(result, call, file, line);
}

}  // namespace vkm

// The call site by __FILE__/__LINE__ (std::source_location needs clang 15; the fuzz build uses 14).
#define VKM_CHECK(call) ::vkm::vkCheck((call), #call, __FILE__, __LINE__)
