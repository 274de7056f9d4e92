#include "vulkan/context.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/error.h"
#include "vulkan/check.h"
#include "vulkan/pipeline_cache_store.h"

namespace vkm {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr const char* kInstallHint =
    "install a Vulkan driver: lavapipe runs on any CPU (Debian: apt-get install mesa-vulkan-drivers, "
    "or run cmake/setup.sh)";

bool hasLayer(const char* name) {
  uint32_t count = 0;
  VKM_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
  std::vector<VkLayerProperties> layers(count);
  VKM_CHECK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
  return std::any_of(layers.begin(), layers.end(), [&](const auto& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool hasInstanceExtension(const char* name) {
  uint32_t count = 0;
  VKM_CHECK(vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr));
  std::vector<VkExtensionProperties> exts(count);
  VKM_CHECK(vkEnumerateInstanceExtensionProperties(nullptr, &count, exts.data()));
  return std::any_of(exts.begin(), exts.end(), [&](const auto& e) { return std::strcmp(e.extensionName, name) == 0; });
}

VkInstance createBareInstance(const std::vector<const char*>& layers, const std::vector<const char*>& extensions,
                              const void* next) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "vkmarch";
  app.pEngineName = "vkmarch";
  app.apiVersion = VK_API_VERSION_1_2;
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pNext = next;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkInstance instance = VK_NULL_HANDLE;
  VkResult result = vkCreateInstance(&info, nullptr, &instance);
  if (result == VK_ERROR_INCOMPATIBLE_DRIVER || result == VK_ERROR_INITIALIZATION_FAILED)
    fail(ErrorKind::Device, std::string("no Vulkan driver could be loaded (vkCreateInstance: ") + vkResultName(result) +
                                "); " + kInstallHint);
  VKM_CHECK(result);
  return instance;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
  uint32_t count = 0;
  VKM_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  VKM_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
  if (devices.empty()) fail(ErrorKind::Device, std::string("no Vulkan device found; ") + kInstallHint);
  return devices;
}

// The first family with compute (graphics+compute preferred: it can present too), passing the filter.
int pickQueueFamily(VkInstance instance, VkPhysicalDevice device, const ContextOptions* options) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  int best = -1;
  for (uint32_t i = 0; i < count; ++i) {
    if (!(families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
    if (options && options->queueFamilyFilter && !options->queueFamilyFilter(instance, device, i)) continue;
    bool graphics = families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT;
    if (best < 0 || (graphics && !(families[best].queueFlags & VK_QUEUE_GRAPHICS_BIT))) best = static_cast<int>(i);
  }
  return best;
}

bool hasDeviceExtension(VkPhysicalDevice device, const char* name) {
  uint32_t count = 0;
  VKM_CHECK(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr));
  std::vector<VkExtensionProperties> extensions(count);
  VKM_CHECK(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data()));
  for (const VkExtensionProperties& e : extensions)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

// Whether the queue family vkmarch would use counts timestamps.
bool queueHasTimestamps(VkInstance instance, VkPhysicalDevice device, const VkPhysicalDeviceLimits& limits) {
  int family = pickQueueFamily(instance, device, nullptr);
  if (family < 0) return false;
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  return families[static_cast<size_t>(family)].timestampValidBits > 0 && limits.timestampComputeAndGraphics;
}

DeviceInfo describe(VkInstance instance, VkPhysicalDevice device, uint32_t index) {
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  subgroup.pNext = &driver;
  VkPhysicalDeviceMaintenance3Properties maintenance3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
  maintenance3.pNext = &subgroup;
  VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  props.pNext = &maintenance3;
  vkGetPhysicalDeviceProperties2(device, &props);
  VkPhysicalDeviceFeatures features{};
  vkGetPhysicalDeviceFeatures(device, &features);
  VkPhysicalDeviceVulkan12Features features12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceAccelerationStructureFeaturesKHR accel{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
  VkPhysicalDeviceRayQueryFeaturesKHR rayQuery{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
  bool rayQueryExtensions = hasDeviceExtension(device, VK_KHR_RAY_QUERY_EXTENSION_NAME) &&
                            hasDeviceExtension(device, VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME) &&
                            hasDeviceExtension(device, VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME);
  if (props.properties.apiVersion >= VK_API_VERSION_1_2) {
    VkPhysicalDeviceFeatures2 features2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features2.pNext = &features12;
    if (rayQueryExtensions) {
      features12.pNext = &accel;
      accel.pNext = &rayQuery;
    }
    vkGetPhysicalDeviceFeatures2(device, &features2);
  }

  DeviceInfo info;
  info.index = index;
  info.name = props.properties.deviceName;
  info.driverName = driver.driverName;
  info.driverInfo = driver.driverInfo;
  info.driverId = driver.driverID;
  info.type = props.properties.deviceType;
  info.apiVersion = props.properties.apiVersion;
  info.shaderFloat64 = features.shaderFloat64;
  info.nonUniformSampledImages = features12.shaderSampledImageArrayNonUniformIndexing;
  info.bufferDeviceAddress = features12.bufferDeviceAddress;
  info.rayQuery = info.bufferDeviceAddress && rayQueryExtensions && accel.accelerationStructure && rayQuery.rayQuery;
  info.subgroupSize = subgroup.subgroupSize;
  info.subgroupShuffle = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                         (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_BALLOT_BIT) &&
                         (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_SHUFFLE_BIT);
  info.subgroupArithmetic = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                            (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT);
  info.timestampPeriodNs = double(props.properties.limits.timestampPeriod);
  info.maxImageDimension2D = props.properties.limits.maxImageDimension2D;
  info.maxTexelBufferElements = props.properties.limits.maxTexelBufferElements;
  info.maxStorageBufferRange = props.properties.limits.maxStorageBufferRange;
  info.maxMemoryAllocationSize = maintenance3.maxMemoryAllocationSize;
  info.timestamps = queueHasTimestamps(instance, device, props.properties.limits);
  if (info.isCpu() && hasDeviceExtension(device, VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME)) {
    VkPhysicalDeviceExternalMemoryHostPropertiesEXT host{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_MEMORY_HOST_PROPERTIES_EXT};
    VkPhysicalDeviceProperties2 hostProps{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    hostProps.pNext = &host;
    vkGetPhysicalDeviceProperties2(device, &hostProps);
    info.hostPointerAlignment = host.minImportedHostPointerAlignment;
  }
  return info;
}

int typeRank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_OTHER: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 4;
    default: return 5;
  }
}

}  // namespace

Validation validationFromEnvironment() {
  const char* value = std::getenv("VKMARCH_VALIDATION");
#ifdef NDEBUG
  constexpr Validation kDefault = Validation::Off;  // release: opt-in
#else
  constexpr Validation kDefault = Validation::On;   // debug builds validate unless told not to
#endif
  if (!value || !*value) return kDefault;
  if (std::strcmp(value, "0") == 0) return Validation::Off;
  if (std::strcmp(value, "fatal") == 0) return Validation::Fatal;
  return Validation::On;
}

std::string DeviceInfo::typeName() const {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

std::string DeviceInfo::apiVersionString() const {
  return std::to_string(VK_API_VERSION_MAJOR(apiVersion)) + "." + std::to_string(VK_API_VERSION_MINOR(apiVersion)) +
         "." + std::to_string(VK_API_VERSION_PATCH(apiVersion));
}

std::vector<DeviceInfo> listDevices() {
  VkInstance instance = createBareInstance({}, {}, nullptr);
  std::vector<DeviceInfo> infos;
  try {
    auto devices = physicalDevices(instance);
    for (uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(instance, devices[i], i));
  } catch (...) {
    vkDestroyInstance(instance, nullptr);
    throw;
  }
  vkDestroyInstance(instance, nullptr);
  return infos;
}

Context::Context(const ContextOptions& options)
    : validation_(options.validation), deviceExtensions_(options.deviceExtensions) {
  try {
    createInstance(options);
    pickDevice(options);
    createDevice();
  } catch (...) {
    release();
    throw;
  }
}

Context::~Context() { release(); }

void Context::release() {
  if (device_) {
    // A destructor cannot throw: report a failed wait and go on releasing.
    if (VkResult r = vkDeviceWaitIdle(device_); r != VK_SUCCESS)
      std::fprintf(stderr, "vkmarch: vkDeviceWaitIdle failed: %s\n", vkResultName(r));
    if (commandPool_) vkDestroyCommandPool(device_, commandPool_, nullptr);
    if (pipelineCache_) {
      VkPhysicalDeviceProperties props;
      vkGetPhysicalDeviceProperties(physical_, &props);
      savePersistentPipelineCache(device_, pipelineCache_, props);
      vkDestroyPipelineCache(device_, pipelineCache_, nullptr);
    }
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
  device_ = VK_NULL_HANDLE;
  commandPool_ = VK_NULL_HANDLE;
  pipelineCache_ = VK_NULL_HANDLE;
  messenger_ = VK_NULL_HANDLE;
  instance_ = VK_NULL_HANDLE;
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                      VkDebugUtilsMessageTypeFlagsEXT,
                                                      const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* self = static_cast<Context*>(user);
  if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    self->validationMessages_.fetch_add(1);
    std::fprintf(stderr, "vulkan validation %s: %s\n",
                 severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning",
                 data->pMessage ? data->pMessage : "");
  }
  return VK_FALSE;
}

void Context::createInstance(const ContextOptions& options) {
  std::vector<const char*> layers;
  std::vector<const char*> extensions = options.instanceExtensions;
  if (validation_ != Validation::Off) {
    if (!hasLayer(kValidationLayer))
      fail(ErrorKind::Device, std::string("validation requested but ") + kValidationLayer +
                                  " is not installed (Debian: apt-get install vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
  }
  debugUtils_ = hasInstanceExtension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (debugUtils_) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

  VkDebugUtilsMessengerCreateInfoEXT messengerInfo{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messengerInfo.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messengerInfo.pfnUserCallback = &Context::onDebugMessage;
  messengerInfo.pUserData = this;
  bool useMessenger = debugUtils_ && validation_ != Validation::Off;
  // Chained into the instance create info too, so instance creation itself is validated.
  instance_ = createBareInstance(layers, extensions, useMessenger ? &messengerInfo : nullptr);
  if (useMessenger) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) fail(ErrorKind::Device, "VK_EXT_debug_utils is listed but vkCreateDebugUtilsMessengerEXT is missing");
    VKM_CHECK(create(instance_, &messengerInfo, nullptr, &messenger_));
  }
  if (debugUtils_)
    setObjectName_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
        vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
}

std::string DeviceChoice::describe() const {
  switch (kind) {
    case Kind::Cpu: return "cpu";
    case Kind::Index: return "device " + std::to_string(index);
    default: return "auto";
  }
}

void Context::pickDevice(const ContextOptions& options) {
  auto devices = physicalDevices(instance_);
  std::vector<DeviceInfo> infos;
  for (uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(instance_, devices[i], i));
  auto usable = [&](uint32_t i) { return pickQueueFamily(instance_, devices[i], &options) >= 0; };

  int chosen = -1;
  const DeviceChoice& want = options.device;
  switch (want.kind) {
    case DeviceChoice::Kind::Auto:
      for (uint32_t i = 0; i < devices.size(); ++i)
        if (usable(i) && (chosen < 0 || typeRank(infos[i].type) < typeRank(infos[static_cast<size_t>(chosen)].type)))
          chosen = static_cast<int>(i);
      break;
    case DeviceChoice::Kind::Cpu:
      for (uint32_t i = 0; i < devices.size() && chosen < 0; ++i)
        if (infos[i].isCpu() && usable(i)) chosen = static_cast<int>(i);
      if (chosen < 0) fail(ErrorKind::Device, std::string("no CPU Vulkan device; ") + kInstallHint);
      break;
    case DeviceChoice::Kind::Index:
      if (want.index >= devices.size())
        fail(ErrorKind::Device, want.describe() + ": there are " + std::to_string(devices.size()) +
                                    " devices (see `vkmarch devices`)");
      chosen = static_cast<int>(want.index);
      if (!usable(want.index)) fail(ErrorKind::Device, want.describe() + ": the device has no suitable queue family");
      break;
  }
  if (chosen < 0) fail(ErrorKind::Device, std::string("no Vulkan device with a compute queue; ") + kInstallHint);
  physical_ = devices[static_cast<size_t>(chosen)];
  info_ = infos[static_cast<size_t>(chosen)];
  queueFamily_ = static_cast<uint32_t>(pickQueueFamily(instance_, physical_, &options));
}

void Context::createDevice() {
  float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queueInfo.queueFamilyIndex = queueFamily_;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;

  VkPhysicalDeviceFeatures features{};
  features.shaderFloat64 = info_.shaderFloat64 ? VK_TRUE : VK_FALSE;
  VkPhysicalDeviceVulkan12Features features12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  features12.shaderSampledImageArrayNonUniformIndexing = info_.nonUniformSampledImages ? VK_TRUE : VK_FALSE;
  features12.bufferDeviceAddress = info_.bufferDeviceAddress ? VK_TRUE : VK_FALSE;
  VkPhysicalDeviceAccelerationStructureFeaturesKHR accel{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
  VkPhysicalDeviceRayQueryFeaturesKHR rayQuery{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
  if (info_.rayQuery) {
    accel.accelerationStructure = VK_TRUE;
    rayQuery.rayQuery = VK_TRUE;
    features12.pNext = &accel;
    accel.pNext = &rayQuery;
    for (const char* e : {VK_KHR_RAY_QUERY_EXTENSION_NAME, VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME,
                          VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME})
      deviceExtensions_.push_back(e);
  }
  if (info_.hostPointerAlignment) deviceExtensions_.push_back(VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME);
  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  if (info_.apiVersion >= VK_API_VERSION_1_2) info.pNext = &features12;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queueInfo;
  info.pEnabledFeatures = &features;
  info.enabledExtensionCount = static_cast<uint32_t>(deviceExtensions_.size());
  info.ppEnabledExtensionNames = deviceExtensions_.data();
  VKM_CHECK(vkCreateDevice(physical_, &info, nullptr, &device_));
  vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
  if (info_.hostPointerAlignment) {
    hostPointerProperties_ = reinterpret_cast<PFN_vkGetMemoryHostPointerPropertiesEXT>(
        vkGetDeviceProcAddr(device_, "vkGetMemoryHostPointerPropertiesEXT"));
    if (!hostPointerProperties_) info_.hostPointerAlignment = 0;
  }

  VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  poolInfo.queueFamilyIndex = queueFamily_;
  VKM_CHECK(vkCreateCommandPool(device_, &poolInfo, nullptr, &commandPool_));
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  pipelineCache_ = createPersistentPipelineCache(device_, props);
}

uint32_t Context::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                                 VkMemoryPropertyFlags preferred) const {
  VkPhysicalDeviceMemoryProperties props;
  vkGetPhysicalDeviceMemoryProperties(physical_, &props);
  int fallback = -1;
  for (uint32_t i = 0; i < props.memoryTypeCount; ++i) {
    if (!(typeBits & (1u << i))) continue;
    VkMemoryPropertyFlags flags = props.memoryTypes[i].propertyFlags;
    if ((flags & required) != required) continue;
    if ((flags & preferred) == preferred) return i;
    if (fallback < 0) fallback = static_cast<int>(i);
  }
  if (fallback < 0) fail(ErrorKind::Device, "the device has no memory type with the properties a buffer needs");
  return static_cast<uint32_t>(fallback);
}

uint32_t Context::hostPointerMemoryTypes(void* pointer) const {
  VkMemoryHostPointerPropertiesEXT props{VK_STRUCTURE_TYPE_MEMORY_HOST_POINTER_PROPERTIES_EXT};
  VKM_CHECK(hostPointerProperties_(device_, VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT, pointer, &props));
  return props.memoryTypeBits;
}

void Context::setName(uint64_t handle, VkObjectType type, const std::string& name) const {
  if (!setObjectName_ || !handle) return;
  VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
  info.objectType = type;
  info.objectHandle = handle;
  info.pObjectName = name.c_str();
  VKM_CHECK(setObjectName_(device_, &info));
}

void Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record) const {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = commandPool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VKM_CHECK(vkAllocateCommandBuffers(device_, &alloc, &cmd));
  VkFence fence = VK_NULL_HANDLE;
  auto cleanup = [&] {
    if (fence) vkDestroyFence(device_, fence, nullptr);
    vkFreeCommandBuffers(device_, commandPool_, 1, &cmd);
  };
  try {
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VKM_CHECK(vkBeginCommandBuffer(cmd, &begin));
    record(cmd);
    VKM_CHECK(vkEndCommandBuffer(cmd));
    VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VKM_CHECK(vkCreateFence(device_, &fenceInfo, nullptr, &fence));
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    VKM_CHECK(vkQueueSubmit(queue_, 1, &submit, fence));
    VKM_CHECK(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX));
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
}

}  // namespace vkm
