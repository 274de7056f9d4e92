// spirv-opt's passes run on every compiled shader: functions inlined, dead code gone, the
// interface and the specialization constants kept; a failing optimizer leaves the input, warned.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/warning.h"
#include "shader/compiler.h"
#include "shader/spirv_optimizer.h"

namespace vkm {
namespace {

// A helper called twice, a branch on a constant and a specialization constant.
constexpr const char* kProbe = R"(#version 460
layout(local_size_x = 8) in;
layout(constant_id = 0) const uint kScale = 3u;
layout(std430, binding = 1) buffer Data { float data[]; };
float twice(float x) { return x + x; }
void main() {
  uint i = gl_GlobalInvocationID.x;
  float v = twice(data[i]) + twice(float(i));
  if (false) v = 0.0;
  data[i] = v * float(kScale);
}
)";

// How often each opcode occurs in a module (words after the 5-word header).
size_t countOpcode(const std::vector<uint32_t>& spirv, uint32_t opcode) {
  size_t count = 0;
  for (size_t i = 5; i < spirv.size();) {
    uint32_t words = spirv[i] >> 16;
    if ((spirv[i] & 0xffffu) == opcode) ++count;
    if (words == 0) break;
    i += words;
  }
  return count;
}

constexpr uint32_t kOpFunction = 54, kOpFunctionCall = 57, kOpSpecConstant = 50, kOpDecorate = 71;

TEST(SpirvOptimizer, CompiledShadersAreInlinedAndKeepTheirInterface) {
  std::vector<uint32_t> spirv = compileShader({"optimizer_probe.comp", {}, "", kProbe}).spirv;
  EXPECT_EQ(countOpcode(spirv, kOpFunctionCall), 0u);  // glslang's module calls twice() twice
  EXPECT_EQ(countOpcode(spirv, kOpFunction), 1u);      // main alone
  EXPECT_EQ(countOpcode(spirv, kOpSpecConstant), 1u);  // kScale, still specializable
  EXPECT_GE(countOpcode(spirv, kOpDecorate), 3u);      // SpecId, Binding, DescriptorSet at least
  // The optimised module is its own fixed point: the passes find nothing left to remove.
  OptimizedSpirv again = optimizeSpirv(spirv, "optimizer_probe.comp");
  ASSERT_TRUE(again.optimized);
  EXPECT_EQ(again.words.size(), spirv.size());
}

TEST(SpirvOptimizer, AFailureKeepsTheInputAndWarns) {
  // A valid header, then an instruction whose word count runs past the end of the module.
  std::vector<uint32_t> broken = {0x07230203u, 0x00010500u, 0u, 16u, 0u, (40u << 16) | 17u, 1u};
  std::vector<std::string> warnings;
  WarningSink previous = setWarningSink([&warnings](const std::string& m) { warnings.push_back(m); });
  OptimizedSpirv result = optimizeSpirv(broken, "broken.comp");
  setWarningSink(previous);
  EXPECT_FALSE(result.optimized);
  EXPECT_EQ(result.words, broken);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("broken.comp"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("unoptimised SPIR-V is used"), std::string::npos) << warnings[0];
}

TEST(SpirvOptimizer, TheOptimizerIsPartOfTheCacheKey) {
  EXPECT_NE(shaderCompilerIdentity().find(spirvOptimizerIdentity()), std::string::npos);
  EXPECT_NE(spirvOptimizerIdentity().find("SPIRV-Tools"), std::string::npos) << spirvOptimizerIdentity();
}

}  // namespace
}  // namespace vkm
