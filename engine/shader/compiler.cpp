#include "shader/compiler.h"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <span>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "cache/disk_cache.h"
#include "core/embedded_files.h"
#include "core/error.h"
#include "core/timer.h"

namespace vkm {
namespace {

std::optional<std::string> readSource(const std::string& path) {
  if (const char* dir = std::getenv("VKMARCH_SHADER_DIR"); dir && *dir) {
    std::ifstream in(std::filesystem::path(dir) / path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }
  if (auto data = findEmbedded(shaders::embeddedFiles(), path)) return std::string(*data);
  return std::nullopt;
}

// "a/b/../c.glsl" -> "a/c.glsl"; keeps paths relative to compute/.
std::string normalize(const std::filesystem::path& p) { return p.lexically_normal().generic_string(); }

constexpr const char* kGeneratedFile = "generated/scene.glsl";

class Includer : public glslang::TShader::Includer {
 public:
  explicit Includer(const std::string& generated) : generated_(generated) {}
  IncludeResult* includeLocal(const char* headerName, const char* includerName, size_t) override {
    std::filesystem::path base = std::filesystem::path(includerName).parent_path();
    return load(normalize(base / headerName));
  }
  IncludeResult* includeSystem(const char* headerName, const char*, size_t) override {
    return load(normalize(headerName));
  }
  void releaseInclude(IncludeResult* result) override {
    if (!result) return;
    delete static_cast<std::string*>(result->userData);
    delete result;
  }

 private:
  IncludeResult* load(const std::string& path) {
    auto text = path == kGeneratedFile ? std::optional<std::string>(generated_) : readSource(path);
    if (!text) return nullptr;  // glslang reports the missing include with file and line
    auto* owned = new std::string(std::move(*text));
    return new IncludeResult(path, owned->data(), owned->size(), owned);
  }
  const std::string& generated_;
};

struct GlslangProcess {
  GlslangProcess() { glslang::InitializeProcess(); }
  ~GlslangProcess() { glslang::FinalizeProcess(); }
};

// Sources from VKMARCH_SHADER_DIR are editable, so they are never cached.
bool cacheable() {
  const char* dir = std::getenv("VKMARCH_SHADER_DIR");
  return !dir || !*dir;
}

// Everything the SPIR-V depends on: the compiler and its settings, every shader source (embedded
// in this binary), the entry, the defines and the generated code.
std::string cacheKey(const ShaderProgramSource& source) {
  return shaderCompilerIdentity() + "\n" + source.entry + "\n" + shaderPreamble(source) + "\n" + source.text + "\n" + source.generated;
}

std::atomic<uint64_t> gCompiles{0}, gMemoryHits{0}, gDiskHits{0};

std::span<const std::byte> asBytes(const std::vector<uint32_t>& words) {
  return std::as_bytes(std::span<const uint32_t>(words));
}

}  // namespace

const char* shaderOriginName(ShaderOrigin origin) {
  switch (origin) {
    case ShaderOrigin::Memory: return "memory";
    case ShaderOrigin::Disk: return "disk";
    default: return "compiled";
  }
}

const std::string& shaderCompilerIdentity() {
  static const std::string identity = [] {
    std::string all;
    for (const EmbeddedFile& f : shaders::embeddedFiles()) all += std::string(f.path) + '\0' + std::string(f.data) + '\0';
    glslang::Version v = glslang::GetVersion();
    return "glslang " + std::to_string(v.major) + "." + std::to_string(v.minor) + "." + std::to_string(v.patch) +
           " vulkan1.2 spv1.5, sources " + fingerprintHex(all);
  }();
  return identity;
}

ShaderCounters shaderCounters() { return {gCompiles.load(), gMemoryHits.load(), gDiskHits.load()}; }

std::string shaderPreamble(const ShaderProgramSource& source) {
  std::string text;
  for (const ShaderDefine& d : source.defines) text += "#define " + d.name + " " + d.value + "\n";
  return text;
}

std::vector<std::string> shaderFiles() {
  std::vector<std::string> files;
  for (const EmbeddedFile& f : shaders::embeddedFiles()) files.emplace_back(f.path);
  return files;
}

namespace {

// GLSL to SPIR-V with glslang (the entry's text, the preamble of defines, the generated includes).
std::vector<uint32_t> glslToSpirv(const ShaderProgramSource& source) {
  auto text = source.text.empty() ? readSource(source.entry) : std::optional<std::string>(source.text);
  if (!text) fail(ErrorKind::Internal, "shader " + source.entry + " not found");
  EShLanguage stage = EShLangCompute;
  glslang::TShader shader(stage);
  const char* strings[] = {text->c_str()};
  const int lengths[] = {static_cast<int>(text->size())};
  const char* names[] = {source.entry.c_str()};
  shader.setStringsWithLengthsAndNames(strings, lengths, names, 1);
  std::string preamble = shaderPreamble(source);
  shader.setPreamble(preamble.c_str());
  shader.setEnvInput(glslang::EShSourceGlsl, stage, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_2);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_5);
  Includer includer(source.generated);
  auto messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
  if (!shader.parse(GetDefaultResources(), 460, false, messages, includer))
    fail(ErrorKind::Internal, "shader compilation failed (" + source.entry + "):\n" + shader.getInfoLog());

  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages))
    fail(ErrorKind::Internal, "shader link failed (" + source.entry + "):\n" + program.getInfoLog());

  std::vector<uint32_t> spirv;
  spv::SpvBuildLogger logger;
  // glslang runs spirv-opt only for HLSL or with optimizeSize, so this SPIR-V is glslang's own.
  // spirv-opt's performance passes (-O) were measured (2026-12-25, README "Compile cost and
  // caches"): lavapipe's pipeline creation 11-48 % shorter, but frames 10-25 % slower on
  // spheres.json and bench_sdf.json, so they stay off.
  glslang::SpvOptions options;
  options.disableOptimizer = false;
  options.optimizeSize = false;
  glslang::GlslangToSpv(*program.getIntermediate(stage), spirv, &logger, &options);
  if (!logger.getAllMessages().empty() && spirv.empty())
    fail(ErrorKind::Internal, "SPIR-V generation failed (" + source.entry + "): " + logger.getAllMessages());
  return spirv;
}

// This process's SPIR-V by cache key, and the lock over it and glslang.
std::mutex gCacheMutex;
std::map<std::string, std::vector<uint32_t>>& memoryCache() {
  static std::map<std::string, std::vector<uint32_t>> cache;
  return cache;
}

}  // namespace

bool shaderInCache(const ShaderProgramSource& source) {
  if (!cacheable()) return false;
  std::string key = cacheKey(source);
  std::lock_guard lock(gCacheMutex);
  if (memoryCache().count(key)) return true;
  std::error_code error;
  return processCache().enabled() && std::filesystem::exists(processCache().entryPath("spirv", key), error);
}

CompiledShader compileShader(const ShaderProgramSource& source) {
  static GlslangProcess process;
  std::lock_guard lock(gCacheMutex);
  auto& cache = memoryCache();

  std::string key = cacheKey(source);
  if (cacheable()) {
    if (auto it = cache.find(key); it != cache.end()) {
      ++gMemoryHits;
      return {it->second, 0.0, true, ShaderOrigin::Memory};
    }
    // SPIR-V is a sequence of 32-bit words starting with the magic number.
    if (auto bytes = processCache().load("spirv", key); bytes && bytes->size() % 4 == 0 && bytes->size() >= 20) {
      std::vector<uint32_t> words(bytes->size() / 4);
      std::memcpy(words.data(), bytes->data(), bytes->size());
      if (words[0] == 0x07230203u) {
        ++gDiskHits;
        cache.emplace(key, words);
        return {std::move(words), 0.0, true, ShaderOrigin::Disk};
      }
    }
  }
  ++gCompiles;

  Stopwatch watch;
  std::vector<uint32_t> spirv = glslToSpirv(source);
  double ms = watch.ms();
  if (cacheable()) {
    cache.emplace(key, spirv);
    processCache().store("spirv", key, asBytes(spirv));
  }
  return {std::move(spirv), ms, false, ShaderOrigin::Compiled};
}

}  // namespace vkm
