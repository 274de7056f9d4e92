#pragma once
// GLSL to SPIR-V with glslang's C++ API. Sources come from the shaders embedded in the binary (or
// from VKMARCH_SHADER_DIR when set, for editing shaders without rebuilding). Errors name the
// shader file and line. Results are cached per process by (entry, defines).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vkm {

struct ShaderDefine {
  std::string name;
  std::string value;
};

struct ShaderProgramSource {
  std::string entry;                  // path under compute/, e.g. "render.comp"
  std::vector<ShaderDefine> defines;  // become the preamble, in this order
  std::string generated;              // scene-generated GLSL, served as #include "generated/scene.glsl"
  std::string text;                   // when set, the entry's source (a shader outside compute/)
};

struct CompiledShader {
  std::vector<uint32_t> spirv;
  double compileMs = 0;  // 0 when it came from the cache
  bool cached = false;
};

CompiledShader compileShader(const ShaderProgramSource& source);

// The preamble text compileShader prepends (useful in error reports and tests).
std::string shaderPreamble(const ShaderProgramSource& source);

// Every shader source file known to the compiler (embedded), relative to compute/.
std::vector<std::string> shaderFiles();

}  // namespace vkm
