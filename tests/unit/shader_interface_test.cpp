// The shader interface read from SPIR-V (vulkan/shader_interface.h) is what the GLSL declares, and
// the check of what the engine binds against it names the binding that disagrees. Every engine
// shader, with every feature compiled in, passes that check against the engine's own binding list.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>

#include "core/embedded_files.h"
#include "core/error.h"
#include "gpu/layout.h"
#include "render/scene_buffers.h"
#include "scene/features.h"
#include "scene/scene_loader.h"
#include "scene/sdf.h"
#include "shader/compiler.h"
#include "vulkan/compute_program.h"
#include "vulkan/shader_interface.h"

namespace vkm {
namespace {

constexpr const char* kProbe = R"(#version 460
#extension GL_EXT_nonuniform_qualifier : require
layout(local_size_x = 4, local_size_y = 2) in;
layout(std140, binding = 0) uniform Header { vec4 scale; };
layout(std430, binding = 3) buffer Data { float data[]; };
layout(std430, binding = 4) readonly buffer Unused { float unused[]; };
layout(binding = 5) uniform sampler2D textures[3];
layout(binding = 6) uniform samplerBuffer texels;
layout(push_constant) uniform Push { uint count; uint pad; vec2 offset; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= count) return;
  data[i] = scale.x * texelFetch(texels, int(i)).x + texture(textures[i % 3u], offset).x;
}
)";

ShaderInterface probeInterface() {
  return reflectShader(compileShader({"interface_probe.comp", {}, "", kProbe}).spirv, "interface_probe.comp");
}

std::vector<BindingSpec> probeEngineBindings() {
  return {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER},
          {3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
          {4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
          {5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 3},
          {6, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER}};
}

std::string mismatch(const std::vector<BindingSpec>& engine, uint32_t pushBytes) {
  try {
    ComputeProgram::layoutFor(probeInterface(), engine, pushBytes, "probe");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Internal);
    return e.what();
  }
  return "";
}

TEST(ShaderInterface, ReadsTheBindingsPushConstantsAndWorkgroupTheGlslDeclares) {
  ShaderInterface s = probeInterface();
  ASSERT_EQ(s.bindings.size(), 4u) << "binding 4 is declared but never used, so it is not part of the interface";
  EXPECT_EQ(s.bindings[0].binding, 0u);
  EXPECT_EQ(s.bindings[0].type, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
  EXPECT_EQ(s.bindings[1].binding, 3u);
  EXPECT_EQ(s.bindings[1].type, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  EXPECT_EQ(s.bindings[1].count, 1u);
  EXPECT_EQ(s.bindings[2].binding, 5u);
  EXPECT_EQ(s.bindings[2].type, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
  EXPECT_EQ(s.bindings[2].count, 3u);
  EXPECT_EQ(s.bindings[2].name, "textures");
  EXPECT_EQ(s.bindings[3].binding, 6u);
  EXPECT_EQ(s.bindings[3].type, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER);
  for (const ShaderBinding& b : s.bindings) EXPECT_EQ(b.set, 0u);
  EXPECT_EQ(s.pushConstantBytes, 16u);
  EXPECT_EQ(s.workgroupSize, (std::array<uint32_t, 3>{4, 2, 1}));
  EXPECT_FALSE(s.workgroupSpecialized);
}

TEST(ShaderInterface, TheLayoutHoldsWhatTheShaderUsesWithTheEnginesCounts) {
  auto layout = ComputeProgram::layoutFor(probeInterface(), probeEngineBindings(), 16, "probe");
  ASSERT_EQ(layout.size(), 4u);
  EXPECT_EQ(layout[0].binding, 0u);
  EXPECT_EQ(layout[1].binding, 3u);
  EXPECT_EQ(layout[2].binding, 5u);
  EXPECT_EQ(layout[2].descriptorCount, 3u);
  EXPECT_EQ(layout[3].binding, 6u);
}

TEST(ShaderInterface, AMismatchNamesTheBindingAndBothSides) {
  auto engine = probeEngineBindings();
  engine[1].type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  EXPECT_EQ(mismatch(engine, 16),
            "probe: the shader's binding 3 (Data) is a storage buffer; the engine binds a uniform buffer there");

  engine = probeEngineBindings();
  engine.erase(engine.begin() + 4);
  EXPECT_EQ(mismatch(engine, 16), "probe: the shader's binding 6 (texels), a uniform texel buffer, is bound by nothing");

  engine = probeEngineBindings();
  engine[3].count = 2;
  EXPECT_EQ(mismatch(engine, 16), "probe: the shader's binding 5 (textures) has 3 element(s); the engine binds 2");

  EXPECT_EQ(mismatch(probeEngineBindings(), 8),
            "probe: the shader declares 16 bytes of push constants; the engine pushes 8");
  EXPECT_EQ(mismatch(probeEngineBindings(), 16), "");
}

TEST(ShaderInterface, NotSpirvIsAnErrorNamingTheShader) {
  std::vector<uint32_t> words = {0x12345678u, 1, 2, 3, 4, 5};
  try {
    reflectShader(words, "garbage.comp");
    FAIL() << "parsed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.comp: spvc_context_parse_spirv failed"), std::string::npos) << e.what();
  }
}

// The render pass's bindings, as the renderer builds them, against its shaders: the über features
// with an SDF object, meshes, AOVs, a refinement list and views, per-pixel outputs as bindings and
// as addresses, in both precisions; the packet shader with what packets allow.
TEST(ShaderInterface, TheRenderShadersUseOnlyWhatTheEngineBinds) {
  SceneDesc scene = parseScene(R"({"objects": [{"type": "sdf", "shape": {"type": "sphere"}}]})", "<test>");
  struct Case {
    const char* entry;
    Precision precision;
    bool addresses, texels;
  };
  for (Case c : {Case{"render.comp", Precision::Float, false, true}, Case{"render.comp", Precision::Double, true, false},
                 Case{"render_packets.comp", Precision::Float, false, true},
                 Case{"render_packets.comp", Precision::Float, true, true}}) {
    bool packets = std::string(c.entry) == "render_packets.comp";
    ShaderPlan f;
    f.precision = c.precision;
    f.pointLights = f.shadows = true;
    if (!packets) {
      f = uberFeatures(f);
      f.sdfCode = generateSdfCode(scene.sdfObjects);
      f.sdfStats = f.multiView = f.refineList = true;
    }
    f.meshes = true;
    f.meshTexels = c.texels;
    f.meshPackets = packets;
    f.outputAddresses = c.addresses;
    f.aovs = true;
    SCOPED_TRACE(std::string(c.entry) + (c.precision == Precision::Double ? " double" : " float") +
                 (c.addresses ? " addresses" : " bindings"));
    CompiledShader shader = compileShader({c.entry, f.defines(), f.sdfCode});
    ShaderInterface s = reflectShader(shader.spirv, c.entry);
    uint32_t push = c.precision == Precision::Double ? uint32_t(sizeof(gpu::LayoutD::DispatchParams))
                                                     : uint32_t(sizeof(gpu::LayoutF::DispatchParams));
    std::vector<VkDescriptorSetLayoutBinding> layout;
    EXPECT_NO_THROW(layout = ComputeProgram::layoutFor(s, renderBindings(f), push, c.entry));
    // The shader reads the scene header and writes the counters whatever the features.
    auto has = [&](uint32_t b) {
      return std::any_of(layout.begin(), layout.end(), [&](const auto& l) { return l.binding == b; });
    };
    EXPECT_TRUE(has(VKM_BINDING_HEADER));
    EXPECT_TRUE(has(VKM_BINDING_COUNTERS));
    EXPECT_EQ(has(VKM_BINDING_OUTPUT), !c.addresses);
    EXPECT_EQ(s.workgroupSize[0] * s.workgroupSize[1] * (packets ? uint32_t(kPacketRays) : 1u),
              uint32_t(VKM_WORKGROUP_X * VKM_WORKGROUP_Y));
  }
}

// Every SceneHeader field is packed each frame, so each must be read by some shader: the struct's
// members from compute/shared/structs.h, looked up as `scene.NAME` in every shader source (the
// kind counts through VKM_KIND_COUNT's `scene.kindCount##ID`).
TEST(ShaderInterface, EverySceneHeaderFieldIsReadBySomeShader) {
  auto source = [](const std::string& path) {
    auto text = findEmbedded(shaders::embeddedFiles(), path);
    EXPECT_TRUE(text) << path;
    return text ? std::string(*text) : std::string();
  };
  std::string structs = source("shared/structs.h");
  size_t begin = structs.find("struct SceneHeader {"), end = structs.find("};", begin);
  ASSERT_NE(begin, std::string::npos);
  std::string body = structs.substr(begin, end - begin);
  std::string shaders;
  for (const std::string& file : shaderFiles())
    if (file != "shared/structs.h") shaders += source(file);
  std::regex member(R"(\n\s*(?:uint|real4|real)\s+(\w+);)");
  int fields = 0;
  for (auto it = std::sregex_iterator(body.begin(), body.end(), member); it != std::sregex_iterator(); ++it) {
    std::string name = (*it)[1];
    if (name.starts_with("headerPad")) continue;
    ++fields;
    bool kindCount = name.starts_with("kindCount");
    std::string use = kindCount ? "scene.kindCount##" : "scene." + name;
    EXPECT_NE(shaders.find(use), std::string::npos) << "SceneHeader::" << name << " is packed but no shader reads it";
  }
  EXPECT_GT(fields, 30);
}

}  // namespace
}  // namespace vkm
