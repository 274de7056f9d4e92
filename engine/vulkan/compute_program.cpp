#include "vulkan/compute_program.h"

#include <algorithm>
#include <atomic>
#include <map>

#include "core/error.h"
#include "vulkan/check.h"
#include "vulkan/context.h"

namespace vkm {

namespace {

std::atomic<uint64_t> gCreated{0};

// The compute pipeline of `spirv`'s main with its specialization constants (ids 0, 1, ... in
// order); its shader module lives only as long as the creation.
VkPipeline createPipeline(VkDevice device, VkPipelineCache cache, std::span<const uint32_t> spirv,
                          std::span<const uint32_t> specialization, VkPipelineLayout layout) {
  VkShaderModuleCreateInfo moduleInfo{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  moduleInfo.codeSize = spirv.size_bytes();
  moduleInfo.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  VKM_CHECK(vkCreateShaderModule(device, &moduleInfo, nullptr, &module));
  std::vector<VkSpecializationMapEntry> entries;
  for (uint32_t i = 0; i < specialization.size(); ++i)
    entries.push_back({i, static_cast<uint32_t>(i * sizeof(uint32_t)), sizeof(uint32_t)});
  VkSpecializationInfo specInfo{static_cast<uint32_t>(entries.size()), entries.data(), specialization.size_bytes(),
                                specialization.data()};
  VkComputePipelineCreateInfo pipelineInfo{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  pipelineInfo.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  pipelineInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipelineInfo.stage.module = module;
  pipelineInfo.stage.pName = "main";
  pipelineInfo.stage.pSpecializationInfo = specialization.empty() ? nullptr : &specInfo;
  pipelineInfo.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkResult result = vkCreateComputePipelines(device, cache, 1, &pipelineInfo, nullptr, &pipeline);
  vkDestroyShaderModule(device, module, nullptr);
  vkCheck(result, "vkCreateComputePipelines(device, cache, 1, &pipelineInfo, nullptr, &pipeline)", __FILE__, __LINE__);
  return pipeline;
}

// A pool for one descriptor set of the given type counts.
VkDescriptorPool createPool(VkDevice device, const std::map<VkDescriptorType, uint32_t>& typeCounts) {
  std::vector<VkDescriptorPoolSize> sizes;
  for (auto [type, count] : typeCounts) sizes.push_back({type, count});
  VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  poolInfo.maxSets = 1;
  poolInfo.poolSizeCount = static_cast<uint32_t>(sizes.size());
  poolInfo.pPoolSizes = sizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VKM_CHECK(vkCreateDescriptorPool(device, &poolInfo, nullptr, &pool));
  return pool;
}

}  // namespace

uint64_t ComputeProgram::created() { return gCreated.load(); }

// What the engine says it binds against what the SPIR-V uses: every binding the shader reaches
// must be one the engine binds, with the same type and element count, and the push-constant
// block must be the size the engine pushes. Bindings the engine lists that the shader does not
// use (a kind's array when the scene has none) are left out of the layout.
std::vector<VkDescriptorSetLayoutBinding> ComputeProgram::layoutFor(const ShaderInterface& shader,
                                                                    std::span<const BindingSpec> engine,
                                                                    uint32_t pushConstantBytes, const std::string& name) {
  std::vector<VkDescriptorSetLayoutBinding> layout;
  for (const ShaderBinding& s : shader.bindings) {
    std::string which = name + ": the shader's binding " + std::to_string(s.binding) + " (" + s.name + ")";
    if (s.set != 0)
      fail(ErrorKind::Internal, which + " is in descriptor set " + std::to_string(s.set) + "; the engine binds set 0 only");
    auto e = std::find_if(engine.begin(), engine.end(), [&](const BindingSpec& b) { return b.binding == s.binding; });
    if (e == engine.end()) fail(ErrorKind::Internal, which + ", a " + descriptorTypeName(s.type) + ", is bound by nothing");
    if (e->type != s.type)
      fail(ErrorKind::Internal, which + " is a " + descriptorTypeName(s.type) + "; the engine binds a " +
                                    descriptorTypeName(e->type) + " there");
    if (s.count && s.count != e->count)
      fail(ErrorKind::Internal, which + " has " + std::to_string(s.count) + " element(s); the engine binds " +
                                    std::to_string(e->count));
    layout.push_back({s.binding, s.type, e->count, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
  }
  if (shader.pushConstantBytes != pushConstantBytes)
    fail(ErrorKind::Internal, name + ": the shader declares " + std::to_string(shader.pushConstantBytes) +
                                  " bytes of push constants; the engine pushes " + std::to_string(pushConstantBytes));
  return layout;
}

ComputeProgram::ComputeProgram(const Context& ctx, std::span<const uint32_t> spirv,
                               std::span<const BindingSpec> bindings, uint32_t pushConstantBytes,
                               std::span<const uint32_t> specialization, const std::string& name)
    : ctx_(ctx), name_(name), interface_(reflectShader(spirv, name)), pushConstantBytes_(pushConstantBytes) {
  VkDevice device = ctx.device();
  try {
    std::vector<VkDescriptorSetLayoutBinding> layoutBindings = layoutFor(interface_, bindings, pushConstantBytes, name);
    std::map<VkDescriptorType, uint32_t> typeCounts;
    for (const VkDescriptorSetLayoutBinding& b : layoutBindings) {
      typeCounts[b.descriptorType] += b.descriptorCount;
      declared_.push_back(b.binding);
    }
    written_.assign(declared_.size(), false);
    VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    setInfo.bindingCount = static_cast<uint32_t>(layoutBindings.size());
    setInfo.pBindings = layoutBindings.data();
    VKM_CHECK(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &setLayout_));

    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, pushConstantBytes};
    VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layoutInfo.setLayoutCount = 1;
    layoutInfo.pSetLayouts = &setLayout_;
    layoutInfo.pushConstantRangeCount = pushConstantBytes ? 1 : 0;
    layoutInfo.pPushConstantRanges = &range;
    VKM_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &layout_));

    pipeline_ = createPipeline(device, ctx.pipelineCache(), spirv, specialization, layout_);
    ++gCreated;
    ctx.setName(reinterpret_cast<uint64_t>(pipeline_), VK_OBJECT_TYPE_PIPELINE, name);

    pool_ = createPool(device, typeCounts);
    VkDescriptorSetAllocateInfo allocInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    allocInfo.descriptorPool = pool_;
    allocInfo.descriptorSetCount = 1;
    allocInfo.pSetLayouts = &setLayout_;
    VKM_CHECK(vkAllocateDescriptorSets(device, &allocInfo, &set_));
  } catch (...) {
    release();
    throw;
  }
}

ComputeProgram::~ComputeProgram() { release(); }

void ComputeProgram::release() {
  VkDevice device = ctx_.device();
  if (pool_) vkDestroyDescriptorPool(device, pool_, nullptr);
  if (pipeline_) vkDestroyPipeline(device, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(device, layout_, nullptr);
  if (setLayout_) vkDestroyDescriptorSetLayout(device, setLayout_, nullptr);
  pool_ = VK_NULL_HANDLE;
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  setLayout_ = VK_NULL_HANDLE;
}

void ComputeProgram::write(uint32_t binding, VkDescriptorType type, uint32_t count,
                           const std::function<void(VkWriteDescriptorSet&)>& payload) const {
  // The engine binds its whole list; what the shader does not use has no slot in the layout.
  auto slot = std::find(declared_.begin(), declared_.end(), binding);
  if (slot == declared_.end()) return;
  written_[size_t(slot - declared_.begin())] = true;
  VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = set_;
  write.dstBinding = binding;
  write.descriptorCount = count;
  write.descriptorType = type;
  payload(write);
  vkUpdateDescriptorSets(ctx_.device(), 1, &write, 0, nullptr);
}

void ComputeProgram::bindBuffer(uint32_t binding, VkBuffer buffer, VkDescriptorType type) const {
  VkDescriptorBufferInfo info{buffer, 0, VK_WHOLE_SIZE};
  write(binding, type, 1, [&](VkWriteDescriptorSet& w) { w.pBufferInfo = &info; });
}

void ComputeProgram::bindTexelBuffer(uint32_t binding, VkBufferView view, VkDescriptorType type) const {
  write(binding, type, 1, [&](VkWriteDescriptorSet& w) { w.pTexelBufferView = &view; });
}

void ComputeProgram::bindAccelerationStructure(uint32_t binding, VkAccelerationStructureKHR structure) const {
  VkWriteDescriptorSetAccelerationStructureKHR as{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR};
  as.accelerationStructureCount = 1;
  as.pAccelerationStructures = &structure;
  write(binding, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1, [&](VkWriteDescriptorSet& w) { w.pNext = &as; });
}

void ComputeProgram::bindSampledImages(uint32_t binding, std::span<const VkDescriptorImageInfo> images) const {
  if (images.empty()) return;
  write(binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, static_cast<uint32_t>(images.size()),
        [&](VkWriteDescriptorSet& w) { w.pImageInfo = images.data(); });
}

void ComputeProgram::bind(VkCommandBuffer cmd) const {
  for (size_t i = 0; i < declared_.size(); ++i)
    if (!written_[i])
      fail(ErrorKind::Internal, name_ + ": binding " + std::to_string(declared_[i]) + ", which the shader uses, was never bound");
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
}

void ComputeProgram::pushConstants(VkCommandBuffer cmd, const void* data, uint32_t bytes) const {
  if (bytes != pushConstantBytes_)
    fail(ErrorKind::Internal, name_ + ": " + std::to_string(bytes) + " bytes pushed; the layout holds " +
                                  std::to_string(pushConstantBytes_));
  vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, bytes, data);
}

}  // namespace vkm
