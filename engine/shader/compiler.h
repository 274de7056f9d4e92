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

enum class ShaderOrigin { Compiled, Memory, Disk };
const char* shaderOriginName(ShaderOrigin origin);  // "compiled", "memory", "disk"

struct CompiledShader {
  std::vector<uint32_t> spirv;
  double compileMs = 0;  // glslang's time; 0 when it came from a cache
  bool cached = false;
  ShaderOrigin origin = ShaderOrigin::Compiled;
};

// Compiles, or takes the SPIR-V from the process's memory or from the persistent cache
// (processCache(), kind "spirv"): keyed by the entry, the defines, the generated code, every
// shader source file and glslang's version, so any change to what would be compiled misses.
CompiledShader compileShader(const ShaderProgramSource& source);

// Whether compileShader would take `source` from a cache (this process's, or the persistent
// one) rather than run glslang: the shader was built on this machine before, so its driver JIT
// likely sits in the driver's own cache too (Mesa's, unless MESA_SHADER_CACHE_DIR moved).
bool shaderInCache(const ShaderProgramSource& source);

// How often this process ran glslang and took SPIR-V from each cache (--stats' compile counter).
struct ShaderCounters {
  uint64_t compiles = 0, memoryHits = 0, diskHits = 0;
};
ShaderCounters shaderCounters();

// The compiler, its settings and a fingerprint of every embedded shader source: part of every
// persistent key whose value depends on what the shaders compute.
const std::string& shaderCompilerIdentity();

// The preamble text compileShader prepends (useful in error reports and tests).
std::string shaderPreamble(const ShaderProgramSource& source);

// Every shader source file known to the compiler (embedded), relative to compute/.
std::vector<std::string> shaderFiles();

}  // namespace vkm
