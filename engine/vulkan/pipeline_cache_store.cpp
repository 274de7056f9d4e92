#include "vulkan/pipeline_cache_store.h"

#include <cstdio>
#include <cstring>
#include <optional>

#include "cache/disk_cache.h"
#include "vulkan/check.h"

namespace vkm {
namespace {
size_t gLoadedBytes = 0;  // what the cache held when this process created it
}

std::string pipelineCacheKey(const VkPhysicalDeviceProperties& props) {
  char text[96];
  std::snprintf(text, sizeof text, "vulkan pipeline cache: vendor %08x device %08x driver %08x uuid ", props.vendorID,
                props.deviceID, props.driverVersion);
  std::string key = text;
  for (uint8_t b : props.pipelineCacheUUID) {
    std::snprintf(text, sizeof text, "%02x", b);
    key += text;
  }
  return key + "\n" + props.deviceName;
}

bool pipelineCacheDataFits(std::span<const std::byte> data, const VkPhysicalDeviceProperties& props) {
  VkPipelineCacheHeaderVersionOne header;
  if (data.size() < sizeof header) return false;
  std::memcpy(&header, data.data(), sizeof header);
  return header.headerSize >= sizeof header && header.headerSize <= data.size() &&
         header.headerVersion == VK_PIPELINE_CACHE_HEADER_VERSION_ONE && header.vendorID == props.vendorID &&
         header.deviceID == props.deviceID &&
         std::memcmp(header.pipelineCacheUUID, props.pipelineCacheUUID, VK_UUID_SIZE) == 0;
}

VkPipelineCache createPersistentPipelineCache(VkDevice device, const VkPhysicalDeviceProperties& props) {
  std::optional<CacheEntry> data = processCache().load("pipelines", pipelineCacheKey(props));
  if (data && !pipelineCacheDataFits(*data, props)) data.reset();
  VkPipelineCacheCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  info.initialDataSize = data ? data->size() : 0;
  info.pInitialData = data ? data->data() : nullptr;
  VkPipelineCache cache = VK_NULL_HANDLE;
  VKM_CHECK(vkCreatePipelineCache(device, &info, nullptr, &cache));
  gLoadedBytes = info.initialDataSize;
  return cache;
}

void savePersistentPipelineCache(VkDevice device, VkPipelineCache cache, const VkPhysicalDeviceProperties& props) {
  if (!processCache().enabled() || !cache) return;
  size_t size = 0;
  if (vkGetPipelineCacheData(device, cache, &size, nullptr) != VK_SUCCESS || size <= gLoadedBytes) return;
  std::vector<std::byte> data(size);
  if (vkGetPipelineCacheData(device, cache, &size, data.data()) != VK_SUCCESS) return;
  data.resize(size);
  processCache().store("pipelines", pipelineCacheKey(props), data);
}

}  // namespace vkm
