#pragma once
// Every VkResult goes through vkCheck: on failure it throws an Error naming the call, the source
// location and the result. It never compiles out.
#include <vulkan/vulkan.h>

#include <source_location>
#include <string>

namespace vkm {

const char* vkResultName(VkResult result);

void vkCheckFailed(VkResult result, const char* call, std::source_location where);

inline void vkCheck(VkResult result, const char* call, std::source_location where = std::source_location::current()) {
  if (result != VK_SUCCESS) vkCheckFailed(result, call, where);
}

}  // namespace vkm

#define VKM_CHECK(call) ::vkm::vkCheck((call), #call)
