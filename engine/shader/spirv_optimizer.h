#pragma once
// spirv-opt's performance passes (`spirv-opt -O`, SPIRV-Tools' C++ API) over glslang's SPIR-V.
// glslang emits every local as a variable behind loads and stores and every function as a call;
// the passes inline, promote to SSA, fold and drop dead code before the driver sees the module.
// lavapipe turns SPIR-V into NIR and optimises that at every vkCreateComputePipelines, cached or
// not, and the pre-optimised module takes it 10-50 % less time (README, "SPIR-V
// optimised before the driver sees it"). The SPIR-V cache keeps the result, so only a compile pays
// the passes.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vkm {

struct OptimizedSpirv {
  std::vector<uint32_t> words;
  bool optimized = false;  // false: the passes failed and `words` is the input (warned)
};

// The optimised module; descriptor bindings and specialization constants are kept even where
// unused, so the interface the engine reflects is the GLSL's. Should the optimizer fail (a bug in
// it, never the input's fault: glslang's output is valid), `shaderName` is warned about and the
// input is returned unchanged, which the driver compiles to the same results, only slower.
OptimizedSpirv optimizeSpirv(std::span<const uint32_t> spirv, const std::string& shaderName);

// SPIRV-Tools' version and the pass list: part of the SPIR-V cache's key.
const std::string& spirvOptimizerIdentity();

}  // namespace vkm
