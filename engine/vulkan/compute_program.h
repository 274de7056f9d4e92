#pragma once
// A compute pipeline with its descriptor set layout, pipeline layout, and one descriptor set.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace vkm {

class Context;

struct BindingSpec {
  uint32_t binding;
  VkDescriptorType type;
  uint32_t count = 1;  // array elements
};

class ComputeProgram {
 public:
  // Compute pipelines this process has created (--stats' pipeline counter).
  static uint64_t created();

  // `specialization[i]` is the value of constant_id i (all 32-bit).
  ComputeProgram(const Context& ctx, std::span<const uint32_t> spirv, std::span<const BindingSpec> bindings,
                 uint32_t pushConstantBytes, std::span<const uint32_t> specialization, const std::string& name);
  ~ComputeProgram();
  ComputeProgram(const ComputeProgram&) = delete;
  ComputeProgram& operator=(const ComputeProgram&) = delete;

  void bindBuffer(uint32_t binding, VkBuffer buffer, VkDescriptorType type) const;
  // A uniform or storage texel buffer (`type`) through `view`.
  void bindTexelBuffer(uint32_t binding, VkBufferView view, VkDescriptorType type) const;
  void bindStorageImage(uint32_t binding, VkImageView view) const;
  void bindAccelerationStructure(uint32_t binding, VkAccelerationStructureKHR structure) const;
  // Combined image samplers, in SHADER_READ_ONLY_OPTIMAL, as the elements of an array binding.
  void bindSampledImages(uint32_t binding, std::span<const VkDescriptorImageInfo> images) const;

  // Binds pipeline and descriptor set on `cmd`.
  void bind(VkCommandBuffer cmd) const;
  void pushConstants(VkCommandBuffer cmd, const void* data, uint32_t bytes) const;

 private:
  void release();
  // One descriptor write of `count` elements at `binding`; `payload` points it at its data.
  void write(uint32_t binding, VkDescriptorType type, uint32_t count,
             const std::function<void(VkWriteDescriptorSet&)>& payload) const;
  const Context& ctx_;
  VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vkm
