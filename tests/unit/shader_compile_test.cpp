// Every entry shader compiles in float and in double with every feature define on (so every module
// in compute/ is compiled), and a shader error names the file and line.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "scene/features.h"
#include "scene/placement.h"
#include "scene/scene_loader.h"
#include "shader/compiler.h"

namespace vkm {
namespace {

ShaderPlan allFeatures(Precision precision) {
  ShaderPlan f;
  f.primitiveKinds.fill(true);
  f.transformedKinds.fill(true);
  f.pointLights = f.directionalLights = f.spotLights = f.warnLights = f.shadows = true;
  f.blinn = f.reflection = f.transparency = f.absorption = f.texturedTransparency = true;
  f.fresnel.fill(true);
  f.textures.fill(true);
  f.imageTextures = 3;
  f.aovs = f.transparentBackground = true;
  // Every SDF node kind, generated as for a scene.
  SceneDesc scene = parseScene(R"({"objects": [{"type": "sdf", "shape": {"type": "smooth_union", "k": 0.2, "children": [
      {"type": "sphere"}, {"type": "box"}, {"type": "round_box", "size": 1, "radius": 0.1}, {"type": "torus"},
      {"type": "capsule"}, {"type": "cylinder"}, {"type": "cone"}, {"type": "ellipsoid"}, {"type": "plane"},
      {"type": "hex_prism", "transform": {"rotate": [10, 20, 30], "scale": 2}, "onion": 0.1, "round": 0.05},
      {"type": "union", "children": [{"type": "sphere"}, {"type": "sphere"}]},
      {"type": "intersection", "children": [{"type": "sphere"}, {"type": "box"}]},
      {"type": "subtraction", "children": [{"type": "box"}, {"type": "sphere"}]},
      {"type": "smooth_intersection", "k": 0.1, "children": [{"type": "sphere"}, {"type": "box"}]},
      {"type": "smooth_subtraction", "k": 0.1, "children": [{"type": "box"}, {"type": "sphere"}]},
      {"type": "displace", "amplitude": 0.05, "frequency": 4, "octaves": 3, "child": {"type": "sphere"}},
      {"type": "repeat", "period": [2, 0, 2], "child": {"type": "sphere"}},
      {"type": "repeat", "period": 3, "count": [2, 1, 3], "child": {"type": "box"}},
      {"type": "twist", "rate": 1, "step_scale": 0.5, "child": {"type": "box"}},
      {"type": "bend", "rate": 0.5, "step_scale": 0.5, "child": {"type": "box"}}]}}]})",
                               "<test>");
  f.sdfCode = generateSdfCode(scene.sdfObjects);
  f.softShadows = f.sdfCentralNormals = f.sdfStats = true;  // the tetrahedron normals: every other render
  f.meshes = f.backfaceCulling = true;
  f.precision = precision;
  return f;
}

TEST(ShaderCompile, EveryEntryInBothPrecisions) {
  int entries = 0;
  for (const std::string& file : shaderFiles()) {
    if (!file.ends_with(".comp")) continue;
    ++entries;
    bool packets = file == "render_packets.comp";  // float, the BVH as texels, in packets only
    enum class MeshPath { RayQuery, Texels, Addresses };
    for (Precision p : {Precision::Float, Precision::Double})
      for (MeshPath path : {MeshPath::RayQuery, MeshPath::Texels, MeshPath::Addresses})
        for (bool oneInstance : {false, true}) {
          if (packets && (p == Precision::Double || path != MeshPath::Texels)) continue;
          ShaderPlan f = allFeatures(p);
          f.meshRayQuery = path == MeshPath::RayQuery;
          f.meshTexels = path == MeshPath::Texels;
          f.oneMeshInstance = oneInstance;
          f.meshPackets = packets;
          CompiledShader s = compileShader({file, f.defines(), f.sdfCode});
          EXPECT_GT(s.spirv.size(), 100u) << file;
          EXPECT_EQ(s.spirv[0], 0x07230203u) << file << ": not SPIR-V";
        }
  }
  EXPECT_GE(entries, 2);
}

// A shadow ray crossing a transparent occluder looks up its textured k_t (a second copy of the
// surface and texture code) only in scenes where a transparent material's texture drives k_t: a
// checker on the floor beside a glass ball does not (whitted.json: JIT 1.25-1.29 -> 1.08-1.11 s,
// frames 1.38x faster).
TEST(ShaderCompile, TexturedTransparencyOnlyWhereATextureDrivesKt) {
  auto define = [](const std::string& materials) {
    SceneDesc scene = parseScene(R"({"materials": {)" + materials + R"(},
      "objects": [{"type": "sphere", "material": "glass"}, {"type": "plane", "point": [0, -1, 0], "material": "floor"}],
      "lights": [{"type": "point", "position": [2, 2, 2]}]})", "<test>");
    PlacedScene placed = placeScene(scene);
    for (const ShaderDefine& d : scenePlan(scene, placed, Precision::Float).defines())
      if (d.name == "VKM_HAS_TEXTURED_TRANSPARENCY") return d.value;
    return std::string("absent");
  };
  const std::string glass = R"("glass": {"kt": 0.9, "ior": 1.5})";
  const std::string checkerFloor = R"("floor": {"texture": {"type": "checker"}})";
  EXPECT_EQ(define(glass + ", " + checkerFloor), "0");
  EXPECT_EQ(define(R"("glass": {"kt": 0.9, "texture": {"type": "stripes", "target": "transparency"}}, "floor": {})"), "1");
  // A texture driving the k_t of an opaque material changes no shadow ray.
  EXPECT_EQ(define(R"("glass": {"texture": {"type": "stripes", "target": "transparency"}}, "floor": {})"), "0");
}

TEST(ShaderCompile, EveryModuleIsEmbedded) {
  std::filesystem::path dir = std::filesystem::path(VKMARCH_TEST_SOURCE_DIR) / ".." / "compute";
  std::vector<std::string> embedded = shaderFiles();
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::string rel = std::filesystem::relative(entry.path(), dir).generic_string();
    EXPECT_NE(std::find(embedded.begin(), embedded.end(), rel), embedded.end()) << rel;
  }
}

TEST(ShaderCompile, ErrorsNameFileAndLine) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "vkmarch-shader-error-test";
  std::filesystem::remove_all(dir);
  std::filesystem::copy(std::filesystem::path(VKMARCH_TEST_SOURCE_DIR) / ".." / "compute", dir,
                        std::filesystem::copy_options::recursive);
  {
    std::ofstream broken(dir / "geometry" / "plane.glsl", std::ios::app);
    broken << "\nthis is not glsl;\n";
  }
  setenv("VKMARCH_SHADER_DIR", dir.c_str(), 1);
  try {
    ShaderPlan f = allFeatures(Precision::Float);
    compileShader({"render.comp", f.defines(), f.sdfCode});
    ADD_FAILURE() << "a broken shader compiled";
  } catch (const Error& e) {
    std::string message = e.what();
    EXPECT_NE(message.find("geometry/plane.glsl:"), std::string::npos) << message;
  }
  unsetenv("VKMARCH_SHADER_DIR");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vkm
