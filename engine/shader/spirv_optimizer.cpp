#include "shader/spirv_optimizer.h"

#include <spirv-tools/libspirv.h>
#include <spirv-tools/optimizer.hpp>

#include "core/warning.h"

namespace vkm {

OptimizedSpirv optimizeSpirv(std::span<const uint32_t> spirv, const std::string& shaderName) {
  spvtools::Optimizer optimizer(SPV_ENV_VULKAN_1_2);
  std::string messages;
  optimizer.SetMessageConsumer([&messages](spv_message_level_t level, const char*, const spv_position_t& position,
                                           const char* message) {
    if (level > SPV_MSG_ERROR) return;
    messages += (messages.empty() ? "" : "; ") + std::string(message) + " (word " + std::to_string(position.index) + ")";
  });
  optimizer.RegisterPerformancePasses();
  spvtools::OptimizerOptions options;
  options.set_run_validator(false);  // glslang's output; the tests validate it under the layers
  options.set_preserve_bindings(true);
  options.set_preserve_spec_constants(true);
  OptimizedSpirv result;
  if (optimizer.Run(spirv.data(), spirv.size(), &result.words, options)) {
    result.optimized = true;
    return result;
  }
  warn("shader " + shaderName + ": spirv-opt's passes failed (" + (messages.empty() ? "no message" : messages) +
       "); the unoptimised SPIR-V is used");
  result.words.assign(spirv.begin(), spirv.end());
  return result;
}

const std::string& spirvOptimizerIdentity() {
  static const std::string identity = std::string("spirv-opt -O (") + spvSoftwareVersionDetailsString() + ")";
  return identity;
}

}  // namespace vkm
