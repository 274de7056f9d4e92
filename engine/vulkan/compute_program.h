#pragma once
// A compute pipeline with its descriptor set layout, pipeline layout, and one descriptor set. The
// layout comes from the SPIR-V's own interface (vulkan/shader_interface.h), checked against the bindings
// and push-constant size the engine says it provides: a mismatch is an error naming the binding.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "vulkan/shader_interface.h"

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

  // `bindings` is everything the engine will bind (a superset of what the shader uses), with the
  // element count of arrays; `specialization[i]` is the value of constant_id i (all 32-bit).
  ComputeProgram(const Context& ctx, std::span<const uint32_t> spirv, std::span<const BindingSpec> bindings,
                 uint32_t pushConstantBytes, std::span<const uint32_t> specialization, const std::string& name);
  ~ComputeProgram();
  ComputeProgram(const ComputeProgram&) = delete;
  ComputeProgram& operator=(const ComputeProgram&) = delete;

  void bindBuffer(uint32_t binding, VkBuffer buffer, VkDescriptorType type) const;
  // A uniform or storage texel buffer (`type`) through `view`.
  void bindTexelBuffer(uint32_t binding, VkBufferView view, VkDescriptorType type) const;
  void bindAccelerationStructure(uint32_t binding, VkAccelerationStructureKHR structure) const;
  // Combined image samplers, in SHADER_READ_ONLY_OPTIMAL, as the elements of an array binding.
  void bindSampledImages(uint32_t binding, std::span<const VkDescriptorImageInfo> images) const;

  // Writes to a binding the shader does not use are dropped.

  // Binds pipeline and descriptor set on `cmd`; every binding the shader uses must have been written.
  void bind(VkCommandBuffer cmd) const;
  void pushConstants(VkCommandBuffer cmd, const void* data, uint32_t bytes) const;

  // What the SPIR-V declares (its workgroup size, for dispatch sizes).
  const ShaderInterface& interface() const { return interface_; }

  // The layout bindings for `shader` given what the engine binds; throws naming the first mismatch.
  static std::vector<VkDescriptorSetLayoutBinding> layoutFor(const ShaderInterface& shader,
                                                             std::span<const BindingSpec> engine,
                                                             uint32_t pushConstantBytes, const std::string& name);

 private:
  void release();
  // One descriptor write of `count` elements at `binding`; `payload` points it at its data.
  void write(uint32_t binding, VkDescriptorType type, uint32_t count,
             const std::function<void(VkWriteDescriptorSet&)>& payload) const;
  const Context& ctx_;
  std::string name_;
  ShaderInterface interface_;
  uint32_t pushConstantBytes_ = 0;
  std::vector<uint32_t> declared_;        // the layout's bindings
  mutable std::vector<bool> written_;     // by declared_ index
  VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vkm
