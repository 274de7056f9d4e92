#include "vulkan/check.h"

#include <filesystem>

#include "core/error.h"

namespace vkm {

const char* vkResultName(VkResult result) {
  switch (result) {
#define VKM_RESULT(name) \
  case name:             \
    return #name;
    VKM_RESULT(VK_SUCCESS)
    VKM_RESULT(VK_NOT_READY)
    VKM_RESULT(VK_TIMEOUT)
    VKM_RESULT(VK_EVENT_SET)
    VKM_RESULT(VK_EVENT_RESET)
    VKM_RESULT(VK_INCOMPLETE)
    VKM_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
    VKM_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    VKM_RESULT(VK_ERROR_INITIALIZATION_FAILED)
    VKM_RESULT(VK_ERROR_DEVICE_LOST)
    VKM_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
    VKM_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
    VKM_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
    VKM_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
    VKM_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
    VKM_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
    VKM_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
    VKM_RESULT(VK_ERROR_FRAGMENTED_POOL)
    VKM_RESULT(VK_ERROR_UNKNOWN)
    VKM_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
    VKM_RESULT(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    VKM_RESULT(VK_ERROR_FRAGMENTATION)
    VKM_RESULT(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    VKM_RESULT(VK_ERROR_SURFACE_LOST_KHR)
    VKM_RESULT(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    VKM_RESULT(VK_SUBOPTIMAL_KHR)
    VKM_RESULT(VK_ERROR_OUT_OF_DATE_KHR)
    VKM_RESULT(VK_ERROR_VALIDATION_FAILED_EXT)
#undef VKM_RESULT
    default:
      return "VkResult(unknown)";
  }
}

void vkCheckFailed(VkResult result, const char* call, const char* file, int line) {
  fail(ErrorKind::Internal, std::string("Vulkan call failed: ") + call + " returned " + vkResultName(result) + " (" +
                                std::filesystem::path(file).filename().string() + ":" + std::to_string(line) + ")");
}

}  // namespace vkm
