// Real models in, through the CLI: a .glb's own textures, MTL texture paths as Windows tools write
// them, a missing texture (a warning; the base colour is used), model files rendered without a
// scene, and --frame. Models from Debian's assimp-testmodels (cmake/setup.sh installs it).
#include <gtest/gtest.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "scene/scene_loader.h"
#include "support/cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using vkm::test::CliRun;
using vkm::test::runCli;
using ModelImportTest = vkm::test::CliFixture;

const fs::path kModels = "/usr/share/assimp/models";

// A channel of an image file as floats.
std::vector<float> channel(const fs::path& path, const std::string& name, int* width = nullptr, int* height = nullptr) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  int ch = spec.channelindex(name);
  if (ch < 0) return {};
  std::vector<float> v(size_t(spec.width) * size_t(spec.height));
  if (spec.channelformat(ch) == OIIO::TypeDesc::UINT32) {  // ids: their values (OIIO's float conversion normalises)
    std::vector<uint32_t> ids(v.size());
    if (!in->read_image(0, 0, ch, ch + 1, OIIO::TypeDesc::UINT32, ids.data())) return {};
    std::copy(ids.begin(), ids.end(), v.begin());
  } else if (!in->read_image(0, 0, ch, ch + 1, OIIO::TypeDesc::FLOAT, v.data())) {
    return {};
  }
  if (width) *width = spec.width;
  if (height) *height = spec.height;
  return v;
}

void requireModels() {
  ASSERT_TRUE(fs::exists(kModels / "glTF2")) << "assimp-testmodels is not installed (bash cmake/setup.sh installs it)";
}

// The box of pixels whose alpha is above 0: x0, y0, x1, y1 (exclusive); all 0 when none.
std::array<int, 4> coveredBox(const std::vector<float>& alpha, int w, int h) {
  std::array<int, 4> box{w, h, 0, 0};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (alpha[size_t(y) * size_t(w) + size_t(x)] > 0) {
        box[0] = std::min(box[0], x), box[1] = std::min(box[1], y);
        box[2] = std::max(box[2], x + 1), box[3] = std::max(box[3], y + 1);
      }
  if (box[2] == 0) box = {0, 0, 0, 0};
  return box;
}

TEST_F(ModelImportTest, AGlbsOwnTextureIsTheSameAsTheFileOne) {
  requireModels();
  // The same box twice: its texture inside the .glb, and as a PNG beside a .gltf.
  fs::path glb = kModels / "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
  fs::path gltf = kModels / "glTF2/BoxTextured-glTF/BoxTextured.gltf";
  fs::path a = dir / "glb.exr", b = dir / "gltf.exr";
  const std::string args = " --width 96 --height 64 --spp 1 --aov albedo -q";
  CliRun r = runCli("render " + glb.string() + args + " -o " + a.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "") << "no warning: the embedded texture is found";
  ASSERT_EQ(runCli("render " + gltf.string() + args + " -o " + b.string()).status, 0);
  for (const char* ch : {"albedo.R", "albedo.G", "albedo.B", "R"}) {
    std::vector<float> x = channel(a, ch), y = channel(b, ch);
    ASSERT_FALSE(x.empty());
    ASSERT_EQ(x, y) << ch;
  }
  // And it is a texture: the albedo takes many values (the base colour alone would be one).
  std::vector<float> red = channel(a, "albedo.R");
  std::sort(red.begin(), red.end());
  EXPECT_GT(std::unique(red.begin(), red.end()) - red.begin(), 50);
}

TEST_F(ModelImportTest, MtlPathsAsWindowsToolsWriteThemAndMissingTextures) {
  // A quad of two triangles: material a's texture is spelt .\Sub\TEX.PNG (the file is sub/tex.png),
  // material b's does not exist.
  fs::create_directories(dir / "sub");
  ASSERT_TRUE(OIIO::ImageBufAlgo::fill({0.25f, 0.5f, 0.75f}, OIIO::ROI(0, 8, 0, 8, 0, 1, 0, 3)).write((dir / "sub/tex.png").string()));
  std::ofstream(dir / "quad.obj") << "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv -1 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
                                     "usemtl a\nf 1/1 2/2 4/4\nusemtl b\nf 1/1 4/4 3/3\n";
  std::ofstream(dir / "quad.mtl") << "newmtl a\nKd 1 1 1\nmap_Kd .\\Sub\\TEX.PNG\nnewmtl b\nKd 0.9 0.1 0.2\nmap_Kd textures\\gone.jpg\n";
  std::string s = scene("s.json", R"({"image": {"width": 40, "height": 40, "samples": 1},
    "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 50},
    "objects": [{"type": "sphere", "center": [5, 5, -9], "radius": 0.1}, {"type": "mesh", "file": "quad.obj"}],
    "lights": [{"type": "directional", "direction": [0, 0, -1]}]})");
  fs::path out = dir / "q.exr";
  CliRun r = runCli("render " + s + " --aov albedo,id -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("vkmarch: warning: " + s + ": /objects/1/file: material 'b': texture 'textures\\gone.jpg' not found"),
            std::string::npos)
      << r.output;
  std::vector<float> red = channel(out, "albedo.R"), green = channel(out, "albedo.G"), blue = channel(out, "albedo.B");
  ASSERT_EQ(red.size(), 1600u);
  // Below the diagonal (material a): the texture, 8-bit sRGB decoded; above it (b): its Kd.
  auto srgbToLinear = [](float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); };
  auto decoded = [&](float v) { return srgbToLinear(std::round(v * 255) / 255); };
  size_t p = 30 * 40 + 25, q = 10 * 40 + 15;
  EXPECT_NEAR(red[p], decoded(0.25f), 2e-3);
  EXPECT_NEAR(green[p], decoded(0.5f), 2e-3);
  EXPECT_NEAR(blue[p], decoded(0.75f), 2e-3);
  EXPECT_NEAR(red[q], 0.9, 1e-6);
  EXPECT_NEAR(green[q], 0.1, 1e-6);
  EXPECT_NEAR(blue[q], 0.2, 1e-6);
}

TEST_F(ModelImportTest, AModelFileRendersFramedWithoutAScene) {
  requireModels();
  // The engine brings its own camera, which --frame replaces by the framed one.
  for (std::string model : {"OBJ/spider.obj", "OBJ/WusonOBJ.obj", "PLY/Wuson.ply",
                            "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb --frame"}) {
    SCOPED_TRACE(model);
    fs::path out = dir / "m.exr";
    CliRun r = runCli("render " + (kModels / model).string() + " --width 160 --height 90 --spp 1 --alpha -o " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    int w = 0, h = 0;
    std::vector<float> alpha = channel(out, "A", &w, &h);
    ASSERT_EQ(alpha.size(), 160u * 90u);
    // The whole model in view, filling most of the narrower extent, near the centre.
    auto box = coveredBox(alpha, w, h);
    EXPECT_GT(box[0], 0);
    EXPECT_GT(box[1], 0);
    EXPECT_LT(box[2], w);
    EXPECT_LT(box[3], h);
    EXPECT_TRUE(box[2] - box[0] > 0.45 * w || box[3] - box[1] > 0.45 * h) << box[0] << "," << box[1] << " " << box[2] << "," << box[3];
    EXPECT_NEAR((box[0] + box[2]) * 0.5, w * 0.5, 0.15 * w);
    EXPECT_NEAR((box[1] + box[3]) * 0.5, h * 0.5, 0.15 * h);
  }
  // Edits apply on top of the framed camera: a placed camera is where it is put and still looks at
  // the model's centre; both placed, the camera is as written (looking at the origin, off the model).
  fs::path edited = dir / "e.exr";
  const std::string spider = (kModels / "OBJ/spider.obj").string() + " --width 160 --height 90 --spp 1 --alpha ";
  CliRun r = runCli("render " + spider + "--set /camera/position=[0,0,4000] -o " + edited.string());
  ASSERT_EQ(r.status, 0) << r.output;
  auto box = coveredBox(channel(edited, "A"), 160, 90);
  EXPECT_LT(box[2] - box[0], 16) << "seen from 4000 away, the spider is small";
  EXPECT_NEAR((box[0] + box[2]) * 0.5, 80, 4) << "and in the middle";
  EXPECT_NEAR((box[1] + box[3]) * 0.5, 45, 4);
  fs::path above = dir / "above.exr";
  r = runCli("render " + spider + "--set /camera/position=[0,400,1] -o " + above.string());
  ASSERT_EQ(r.status, 0) << r.output;
  box = coveredBox(channel(above, "A"), 160, 90);
  EXPECT_NEAR((box[0] + box[2]) * 0.5, 80, 0.15 * 160) << "seen from above, the spider is in the middle";
  EXPECT_NEAR((box[1] + box[3]) * 0.5, 45, 0.15 * 90);
  fs::path aside = dir / "aside.exr";
  r = runCli("render " + spider + "--set /camera/position=[0,400,1] --set /camera/look_at=[300,400,1] -o " + aside.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<float> empty = channel(aside, "A");
  EXPECT_EQ(*std::max_element(empty.begin(), empty.end()), 0.0f) << "looking away from the model, nothing is hit";
}

TEST_F(ModelImportTest, FrameFitsAnySceneInView) {
  // A sphere off to the side and far away: --frame centres it and fits it.
  std::string s = scene("s.json", R"({"image": {"width": 80, "height": 60, "samples": 1},
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
    "objects": [{"type": "sphere", "center": [60, 12, -80], "radius": 2}, {"type": "plane", "normal": [0, 1, 0], "point": [0, -50, 0]}],
    "lights": [{"type": "directional", "direction": [0, -1, -1]}]})");
  fs::path before = dir / "b.exr", after = dir / "a.exr";
  ASSERT_EQ(runCli("render " + s + " --aov id -o " + before.string()).status, 0);
  CliRun r = runCli("render " + s + " --frame --aov id -o " + after.string());
  ASSERT_EQ(r.status, 0) << r.output;
  auto sphereBox = [](const std::vector<float>& id) {
    std::vector<float> mask(id.size());
    for (size_t i = 0; i < id.size(); ++i) mask[i] = id[i] == 1.0f ? 1.0f : 0.0f;
    return coveredBox(mask, 80, 60);
  };
  std::vector<float> idBefore = channel(before, "id.id"), idAfter = channel(after, "id.id");
  ASSERT_EQ(idAfter.size(), 80u * 60u);
  EXPECT_EQ(sphereBox(idBefore)[2], 0) << "out of view before";
  auto box = sphereBox(idAfter);
  EXPECT_NEAR((box[0] + box[2]) * 0.5, 40, 2);
  EXPECT_NEAR((box[1] + box[3]) * 0.5, 30, 2);
  // Its bounding cube fitted in the narrower (vertical) field of view with a tenth to spare: the
  // cube's near face at d - r with d = r (1 + 1.1 / tan 20 deg), so the sphere spans
  // 2 tan(asin(r / d)) / (2 tan 20 deg) of the 60 rows.
  double tanY = std::tan(20.0 * M_PI / 180), d = 1 + 1.1 / tanY;
  EXPECT_NEAR(box[3] - box[1], 60 * std::tan(std::asin(1 / d)) / tanY, 2);
}

// A glTF file's cameras and KHR_lights_punctual lights render as the same camera and lights
// written by hand in a scene (model_extras.h gives the mapping).
constexpr const char* kGltfWithCamerasAndLights = R"({
 "asset": {"version": "2.0"},
 "extensionsUsed": ["KHR_lights_punctual"],
 "extensions": {"KHR_lights_punctual": {"lights": [
   {"type": "point", "color": [1, 0.5, 0.25], "intensity": 2, "name": "bulb"},
   {"type": "spot", "color": [1, 1, 1], "intensity": 5, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.5}},
   {"type": "directional", "color": [0.5, 0.5, 1], "intensity": 0.3}]}},
 "scenes": [{"nodes": [0, 1, 2, 3, 4, 5]}],
 "nodes": [
   {"mesh": 0},
   {"camera": 0, "name": "Front", "translation": [0, 1, 5]},
   {"camera": 1, "name": "Top", "translation": [0, 6, 0], "rotation": [-0.7071068, 0, 0, 0.7071068]},
   {"name": "BulbNode", "translation": [2, 3, 1], "extensions": {"KHR_lights_punctual": {"light": 0}}},
   {"name": "SpotNode", "translation": [0, 4, 0], "rotation": [-0.7071068, 0, 0, 0.7071068], "extensions": {"KHR_lights_punctual": {"light": 1}}},
   {"name": "SunNode", "rotation": [-0.3826834, 0, 0, 0.9238795], "extensions": {"KHR_lights_punctual": {"light": 2}}}],
 "cameras": [{"type": "perspective", "perspective": {"yfov": 0.6, "aspectRatio": 1.5, "znear": 0.1}},
             {"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.1}}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
 "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,AACAvwAAAAAAAIC/AACAPwAAAAAAAIC/AAAAAAAAAAAAAIA/AAABAAIAAAA="}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [-1, 0, -1], "max": [1, 0, 1]},
               {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";

TEST_F(ModelImportTest, GltfCamerasAndLightsAreTheirHandWrittenEquivalents) {
  std::ofstream(dir / "lit.gltf") << kGltfWithCamerasAndLights;
  const std::string head = R"({"image": {"width": 72, "height": 48, "samples": 1},
    "materials": {"w": {"color": 0.7, "ks": 0.3, "shininess": 20}},
    "objects": [{"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "w"}, {"type": "plane", "material": "w"}],)";
  std::string fromFile = scene("from.json", head + R"(
    "camera": {"from": "lit.gltf#Front"}, "lights": [{"from": "lit.gltf"}]})");
  // Front: at (0, 1, 5) looking down -Z, yfov 0.6 rad. The bulb: 2 cd of (1, 0.5, 0.25) at (2, 3, 1),
  // inverse square; the spot: 5 cd straight down from (0, 4, 0), outer cone 0.5 rad, half at
  // 0.35 rad (a = ln 0.5 / ln cos 0.35); the sun: -Z turned -45 degrees about X.
  std::string byHand = scene("hand.json", head + R"(
    "camera": {"position": [0, 1, 5], "look_at": [0, 1, 4], "up": [0, 1, 0], "fov": 34.37746770784939},
    "lights": [{"type": "point", "position": [2, 3, 1], "intensity": [2, 1, 0.5], "attenuation": [1e-4, 0, 1]},
               {"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "intensity": 5, "attenuation": [1e-4, 0, 1],
                "angle": 28.64788975654116, "exponent": 11.082738257088964},
               {"type": "directional", "direction": [0, -0.70710678, -0.70710678], "intensity": [0.15, 0.15, 0.3]}]})");
  fs::path a = dir / "a.exr", b = dir / "b.exr";
  CliRun r = runCli("render " + fromFile + " -o " + a.string());
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_EQ(runCli("render " + byHand + " -o " + b.string()).status, 0);
  OIIO::ImageBuf x(a.string()), y(b.string());
  // Assimp keeps node transforms in float: positions agree to about 1e-7.
  auto cmp = OIIO::ImageBufAlgo::compare(x, y, 1e-4f, 1e-4f);
  EXPECT_EQ(cmp.nfail, 0u) << "max difference " << cmp.maxerror << " at " << cmp.maxx << ", " << cmp.maxy;
  // And each light counts: without the file's lights the image differs.
  OIIO::ImageBufAlgo::PixelStats stats = OIIO::ImageBufAlgo::computePixelStats(x);
  EXPECT_GT(stats.avg[0], 0.05f);

  // The other camera by name, and names that are not there.
  fs::path top = dir / "t.exr";
  ASSERT_EQ(runCli("render " + fromFile + " --set '/camera/from=\"lit.gltf#Top\"' --aov normal -o " + top.string()).status, 0);
  std::vector<float> ny = channel(top, "normal.Y");
  ASSERT_EQ(ny.size(), 72u * 48u);
  EXPECT_NEAR(ny[24 * 72 + 36], 1.0, 5e-3) << "from above, the sphere's top faces the camera";
  for (const fs::path& f : {a, b, top}) fs::remove(f);
  expectFailure("render " + fromFile + " --set '/camera/from=\"lit.gltf#Tpo\"'",
                "from.json: /camera/from: " + (dir / "lit.gltf").string() + " has no camera named 'Tpo'; did you mean 'Top'? (it has: Front, Top)",
                1, "", {".gltf"});
  expectFailure("render " + fromFile + " --set '/lights/0/from=\"lit.gltf#lamp\"'", "has no light named 'lamp'", 1, "", {".gltf"});
}

}  // namespace

// A model file's camera and lights are references until the build: the description reads no
// file (a missing one fails only when built, at its "from"), and the build puts the file's lights
// in the place of the entry that names them, the scene's camera fields over the file's camera.
TEST_F(ModelImportTest, ModelCamerasAndLightsAreReadByTheBuildInTheirPlaces) {
  using namespace vkm;
  const std::string file = (dir / "scene.json").string();
  SceneDesc missing = describeScene(parseJson(R"({"camera": {"from": "missing.gltf"}, "lights": [{"from": "missing.gltf"}]})", file), file);
  EXPECT_TRUE(missing.cameraFromModel.has_value());
  EXPECT_TRUE(missing.lights.empty());
  try {
    buildScene(missing);
    FAIL() << "built a scene whose model file is missing";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: /camera/from: "), std::string::npos) << e.what();
  }

  std::ofstream(dir / "lit.gltf") << kGltfWithCamerasAndLights;
  SceneDesc s = describeScene(parseJson(R"({"camera": {"from": "lit.gltf#Top", "fov": 50},
    "lights": [{"type": "point", "position": [0, 9, 0]}, {"from": "lit.gltf#BulbNode", "intensity_scale": 2, "shadows": false},
               {"type": "directional", "direction": [0, -1, 0]}]})", file), file);
  ASSERT_EQ(s.lights.size(), 2u);
  buildScene(s);
  ASSERT_EQ(s.lights.size(), 3u);
  EXPECT_EQ(s.lights[0].kind, LightKind::Point);
  EXPECT_EQ(s.lights[1].where, "/lights/1");
  EXPECT_NEAR(s.lights[1].position.x, 2.0, 1e-6);  // BulbNode at (2, 3, 1)
  EXPECT_NEAR(s.lights[1].intensity.x, 4.0, 1e-6);  // 2 cd of red 1, times 2
  EXPECT_FALSE(s.lights[1].castsShadows);
  EXPECT_EQ(s.lights[2].kind, LightKind::Directional);
  EXPECT_NEAR(s.camera.position.y, 6.0, 1e-6);  // Top, at (0, 6, 0)
  EXPECT_EQ(s.camera.fovY, 50.0);               // the scene's field over the file's
  EXPECT_FALSE(s.cameraFromModel.has_value());

  // Two bad entries: the first in the file is the one reported.
  SceneDesc bad = describeScene(parseJson(R"({"lights": [{"from": "lit.gltf#Nope"}, {"from": "missing.gltf"}]})", file), file);
  try {
    buildScene(bad);
    FAIL() << "built a scene naming a light the file lacks";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: /lights/0/from: "), std::string::npos) << e.what();
  }
}
