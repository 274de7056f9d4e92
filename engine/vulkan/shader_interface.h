#pragma once
// What a compiled compute shader declares, read from its SPIR-V with SPIRV-Cross: the descriptor
// bindings it uses (set, binding, type, array size), its push-constant block's size and its
// workgroup size. The engine builds descriptor set layouts from it and checks what it binds
// against it, so a binding, a type or a push-constant size that drifts between GLSL and C++ is an
// error naming the binding, not a validation message or a wrong image.
#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vkm {

struct ShaderBinding {
  uint32_t set = 0;
  uint32_t binding = 0;
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;
  uint32_t count = 1;  // array elements; 0 for a run-time sized array
  std::string name;    // the block's or variable's name in the GLSL
};

struct ShaderInterface {
  std::vector<ShaderBinding> bindings;  // by binding number
  uint32_t pushConstantBytes = 0;       // declared size of the push-constant block (0: none)
  std::array<uint32_t, 3> workgroupSize{1, 1, 1};
  bool workgroupSpecialized = false;    // local_size_*_id: the sizes above are the defaults
};

// Reads the interface of `spirv`'s one compute entry point, counting only the resources the
// entry point reaches. Throws Error(Internal) naming `name` when the module cannot be parsed.
ShaderInterface reflectShader(std::span<const uint32_t> spirv, const std::string& name);

// "storage buffer", "uniform buffer", ... for messages.
const char* descriptorTypeName(VkDescriptorType type);

}  // namespace vkm
