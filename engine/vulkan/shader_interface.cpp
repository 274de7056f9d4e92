#include "vulkan/shader_interface.h"

#include <spirv_cross/spirv_cross_c.h>

#include <algorithm>
#include <memory>

#include "core/error.h"

namespace vkm {
namespace {

struct ContextDeleter {
  void operator()(spvc_context_s* c) const { spvc_context_destroy(c); }
};

// A SPIRV-Cross resource list and the descriptor type of its members. Texel buffers are images of
// dimension Buffer to SPIRV-Cross: `texelType` is theirs (MAX_ENUM where the list has none).
struct Resource {
  spvc_resource_type kind;
  VkDescriptorType type;
  VkDescriptorType texelType = VK_DESCRIPTOR_TYPE_MAX_ENUM;
};

const Resource kResources[] = {
    {SPVC_RESOURCE_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER},
    {SPVC_RESOURCE_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
    {SPVC_RESOURCE_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER},
    {SPVC_RESOURCE_TYPE_SEPARATE_SAMPLERS, VK_DESCRIPTOR_TYPE_SAMPLER},
    {SPVC_RESOURCE_TYPE_ACCELERATION_STRUCTURE, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR},
    {SPVC_RESOURCE_TYPE_SEPARATE_IMAGE, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER},
    {SPVC_RESOURCE_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER},
};

VkDescriptorType descriptorType(spvc_compiler compiler, const Resource& kind, const spvc_reflected_resource& r) {
  if (kind.texelType == VK_DESCRIPTOR_TYPE_MAX_ENUM) return kind.type;
  spvc_type type = spvc_compiler_get_type_handle(compiler, r.type_id);
  return spvc_type_get_image_dimension(type) == SpvDimBuffer ? kind.texelType : kind.type;
}

// Elements of a binding: the product of its array dimensions; 0 when one is run-time sized.
uint32_t elementCount(spvc_compiler compiler, spvc_type_id typeId) {
  spvc_type type = spvc_compiler_get_type_handle(compiler, typeId);
  uint32_t count = 1;
  for (unsigned d = 0; d < spvc_type_get_num_array_dimensions(type); ++d) {
    if (!spvc_type_array_dimension_is_literal(type, d)) return 0;  // sized by a specialization constant
    count *= spvc_type_get_array_dimension(type, d);
  }
  return count;
}

// Throws naming the shader and the SPIRV-Cross call that failed.
void check(spvc_context context, spvc_result result, const char* call, const std::string& name) {
  if (result != SPVC_SUCCESS)
    fail(ErrorKind::Internal, name + ": " + call + " failed: " + spvc_context_get_last_error_string(context));
}

std::vector<ShaderBinding> bindingsOf(spvc_context context, spvc_compiler compiler, spvc_resources resources,
                                      const std::string& name) {
  std::vector<ShaderBinding> out;
  for (const Resource& kind : kResources) {
    const spvc_reflected_resource* list = nullptr;
    size_t count = 0;
    check(context, spvc_resources_get_resource_list_for_type(resources, kind.kind, &list, &count),
          "spvc_resources_get_resource_list_for_type", name);
    for (size_t i = 0; i < count; ++i) {
      const spvc_reflected_resource& r = list[i];
      ShaderBinding b;
      b.set = spvc_compiler_get_decoration(compiler, r.id, SpvDecorationDescriptorSet);
      b.binding = spvc_compiler_get_decoration(compiler, r.id, SpvDecorationBinding);
      b.type = descriptorType(compiler, kind, r);
      b.count = elementCount(compiler, r.type_id);
      b.name = r.name && *r.name ? r.name : spvc_compiler_get_name(compiler, r.base_type_id);
      out.push_back(std::move(b));
    }
  }
  std::sort(out.begin(), out.end(), [](const ShaderBinding& a, const ShaderBinding& b) {
    return a.set != b.set ? a.set < b.set : a.binding < b.binding;
  });
  return out;
}

}  // namespace

ShaderInterface reflectShader(std::span<const uint32_t> spirv, const std::string& name) {
  spvc_context raw = nullptr;
  if (spvc_context_create(&raw) != SPVC_SUCCESS) fail(ErrorKind::Internal, name + ": spvc_context_create failed");
  std::unique_ptr<spvc_context_s, ContextDeleter> context(raw);
  spvc_parsed_ir ir = nullptr;
  check(raw, spvc_context_parse_spirv(raw, spirv.data(), spirv.size(), &ir), "spvc_context_parse_spirv", name);
  spvc_compiler compiler = nullptr;
  check(raw, spvc_context_create_compiler(raw, SPVC_BACKEND_NONE, ir, SPVC_CAPTURE_MODE_TAKE_OWNERSHIP, &compiler),
        "spvc_context_create_compiler", name);
  if (spvc_compiler_get_execution_model(compiler) != SpvExecutionModelGLCompute)
    fail(ErrorKind::Internal, name + ": the SPIR-V's entry point is not a compute shader");
  // Only what the entry point reaches: a declared, unused block is no part of the interface.
  spvc_set active = nullptr;
  check(raw, spvc_compiler_get_active_interface_variables(compiler, &active),
        "spvc_compiler_get_active_interface_variables", name);
  spvc_resources resources = nullptr;
  check(raw, spvc_compiler_create_shader_resources_for_active_variables(compiler, &resources, active),
        "spvc_compiler_create_shader_resources_for_active_variables", name);

  ShaderInterface out;
  out.bindings = bindingsOf(raw, compiler, resources, name);
  const spvc_reflected_resource* push = nullptr;
  size_t pushCount = 0;
  check(raw, spvc_resources_get_resource_list_for_type(resources, SPVC_RESOURCE_TYPE_PUSH_CONSTANT, &push, &pushCount),
        "spvc_resources_get_resource_list_for_type", name);
  if (pushCount) {
    size_t bytes = 0;
    spvc_type block = spvc_compiler_get_type_handle(compiler, push[0].base_type_id);
    check(raw, spvc_compiler_get_declared_struct_size(compiler, block, &bytes), "spvc_compiler_get_declared_struct_size",
          name);
    out.pushConstantBytes = static_cast<uint32_t>(bytes);
  }
  for (unsigned d = 0; d < 3; ++d)
    out.workgroupSize[d] = spvc_compiler_get_execution_mode_argument_by_index(compiler, SpvExecutionModeLocalSize, d);
  spvc_specialization_constant x{}, y{}, z{};
  spvc_compiler_get_work_group_size_specialization_constants(compiler, &x, &y, &z);
  out.workgroupSpecialized = x.id || y.id || z.id;
  return out;
}

const char* descriptorTypeName(VkDescriptorType type) {
  switch (type) {
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: return "uniform buffer";
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: return "storage buffer";
    case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER: return "combined image sampler";
    case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE: return "sampled image";
    case VK_DESCRIPTOR_TYPE_SAMPLER: return "sampler";
    case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: return "storage image";
    case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER: return "uniform texel buffer";
    case VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER: return "storage texel buffer";
    case VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR: return "acceleration structure";
    default: return "descriptor";
  }
}

}  // namespace vkm
