#pragma once
// The Vulkan instance, the chosen physical device, one logical device and its queue. Every other
// Vulkan object is owned by a smaller RAII type that borrows the context, which outlives them.
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace vkm {

enum class Validation { Off, On, Fatal };

// Which physical device a Context takes: the best (a GPU before a CPU device), the first CPU
// device, or one by its index in `vkmarch devices`. The CLI's --device parses into it.
struct DeviceChoice {
  enum class Kind { Auto, Cpu, Index };
  Kind kind = Kind::Auto;
  uint32_t index = 0;  // Kind::Index
  std::string describe() const;  // "auto", "cpu", "device 2"
  bool operator==(const DeviceChoice&) const = default;
};

struct ContextOptions {
  DeviceChoice device;
  Validation validation = Validation::Off;
  // Instance extensions a window system needs (the preview's surface).
  std::vector<const char*> instanceExtensions;
  // Device extensions required (the preview's VK_KHR_swapchain).
  std::vector<const char*> deviceExtensions;
  // Where set, the queue family must also be able to present (the preview passes its surface test).
  std::function<bool(VkInstance, VkPhysicalDevice, uint32_t family)> queueFamilyFilter;
};

// Reads VKMARCH_VALIDATION: 0 Off, "fatal" Fatal (non-zero exit on any message), anything else On;
// unset: On in debug builds, Off in release builds.
Validation validationFromEnvironment();

struct DeviceInfo {
  uint32_t index = 0;
  std::string name;
  std::string driverName;
  std::string driverInfo;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  VkDriverId driverId{};
  uint32_t apiVersion = 0;
  bool shaderFloat64 = false;
  bool subgroupArithmetic = false;  // in compute shaders
  bool subgroupShuffle = false;     // ballot (broadcast) and shuffle in compute shaders
  uint32_t subgroupSize = 0;
  bool timestamps = false;          // on the chosen queue family
  bool nonUniformSampledImages = false;  // shaderSampledImageArrayNonUniformIndexing (image textures)
  bool bufferDeviceAddress = false;      // meshes: buffers past maxStorageBufferRange, through addresses
  bool rayQuery = false;                 // VK_KHR_ray_query + VK_KHR_acceleration_structure (mesh backend)
  double timestampPeriodNs = 1.0;
  uint32_t maxImageDimension2D = 0;
  uint64_t maxStorageBufferRange = 0;
  uint64_t maxMemoryAllocationSize = 0;  // one buffer's memory (VkPhysicalDeviceMaintenance3Properties)
  uint32_t maxTexelBufferElements = 0;
  // VK_EXT_external_memory_host on a CPU device: big buffers live in memory vkmarch allocates
  // (vulkan/resources.cpp). 0: not used.
  uint64_t hostPointerAlignment = 0;

  bool isCpu() const { return type == VK_PHYSICAL_DEVICE_TYPE_CPU; }
  std::string typeName() const;
  std::string apiVersionString() const;
};

// Lists every physical device; throws Error(Device) when there is none.
std::vector<DeviceInfo> listDevices();

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physicalDevice() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queueFamily() const { return queueFamily_; }
  VkCommandPool commandPool() const { return commandPool_; }
  // One pipeline cache for the process: renderers rebuilt for scenes of the same shape reuse the
  // driver's compiled code.
  VkPipelineCache pipelineCache() const { return pipelineCache_; }
  const DeviceInfo& info() const { return info_; }

  uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) const;
  // The memory types host memory at `pointer` can be imported as (info().hostPointerAlignment).
  uint32_t hostPointerMemoryTypes(void* pointer) const;

  // Gives a Vulkan object a name that validation messages and debuggers show.
  void setName(uint64_t handle, VkObjectType type, const std::string& name) const;

  // Validation messages (warnings and errors) seen so far.
  uint64_t validationMessages() const { return validationMessages_.load(); }
  bool validationEnabled() const { return validation_ != Validation::Off; }

  // Records, submits and waits for a one-off command buffer.
  void submitAndWait(const std::function<void(VkCommandBuffer)>& record) const;

 private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                      VkDebugUtilsMessageTypeFlagsEXT types,
                                                      const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                      void* user);
  void createInstance(const ContextOptions& options);
  void pickDevice(const ContextOptions& options);
  void createDevice();
  void release();

  Validation validation_ = Validation::Off;
  std::vector<const char*> deviceExtensions_;
  std::atomic<uint64_t> validationMessages_{0};
  bool debugUtils_ = false;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  DeviceInfo info_;
  uint32_t queueFamily_ = 0;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  VkPipelineCache pipelineCache_ = VK_NULL_HANDLE;
  PFN_vkSetDebugUtilsObjectNameEXT setObjectName_ = nullptr;
  PFN_vkGetMemoryHostPointerPropertiesEXT hostPointerProperties_ = nullptr;
};

}  // namespace vkm
