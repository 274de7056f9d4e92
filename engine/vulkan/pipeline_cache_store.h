#pragma once
// The Vulkan pipeline cache kept across processes in the persistent cache (kind "pipelines"),
// one entry per device and driver (vendor, device id, driver version, pipelineCacheUUID). Data
// whose header does not name this device and driver is never handed to the driver.
#include <vulkan/vulkan.h>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace vkm {

// The persistent-cache key of a device's pipeline cache.
std::string pipelineCacheKey(const VkPhysicalDeviceProperties& props);

// Whether `data` starts with a VkPipelineCacheHeaderVersionOne for exactly this device and driver.
bool pipelineCacheDataFits(std::span<const std::byte> data, const VkPhysicalDeviceProperties& props);

// Creates the device's pipeline cache, seeded from the persistent cache when a fitting entry exists.
VkPipelineCache createPersistentPipelineCache(VkDevice device, const VkPhysicalDeviceProperties& props);

// Writes the cache's data back when it grew since it was loaded (best effort: never throws).
void savePersistentPipelineCache(VkDevice device, VkPipelineCache cache, const VkPhysicalDeviceProperties& props);

}  // namespace vkm
