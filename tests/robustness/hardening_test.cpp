// Inputs that once crashed, hung, exhausted memory or lied (the hardening campaign), each through
// the CLI as a user meets it: a clear one-line refusal before any work, or a correct render.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli_fixture.h"

namespace vkm::test {
namespace {

namespace fs = std::filesystem;

using HardeningTest = CliFixture;

const std::string kImage = R"("image": {"width": 16, "height": 8})";

std::string sdfScene(const std::string& shape) {
  return "{" + kImage + R"(, "objects": [{"type": "sdf", "shape": )" + shape + "}]}";
}

// A PLY triangle (positions only) with `faces` as its face lines.
std::string ply(const std::string& header, const std::string& body) {
  return "ply\nformat ascii 1.0\n" + header + "end_header\n" + body;
}
const std::string kTriangleHeader =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\n";
const std::string kTriangleBody = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

std::string meshScene(const std::string& file) {
  return "{" + kImage + R"(, "camera": {"position": [0.3, 0.3, 3], "look_at": [0.3, 0.3, 0]},
    "objects": [{"type": "mesh", "file": ")" + file + R"("}], "lights": [{"type": "point", "position": [0, 0, 5]}]})";
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

TEST_F(HardeningTest, DeepSdfTreeIsRefusedBeforeParsingIt) {
  std::string shape = R"({"type": "sphere"})";
  for (int i = 0; i < 6000; ++i) shape = R"({"type": "twist", "rate": 0.1, "child": )" + shape + "}";
  auto start = std::chrono::steady_clock::now();
  expectFailure("render " + scene("deep.json", sdfScene(shape)), "SDF tree nested deeper than 32 nodes");
  EXPECT_LT(seconds(start), 10.0) << "refused before any shader work";
}

TEST_F(HardeningTest, SdfNodeCountIsBounded) {
  std::string children;
  for (int i = 0; i < 300; ++i) children += std::string(i ? ", " : "") + R"({"type": "sphere", "radius": 0.1})";
  expectFailure("render " + scene("wide.json", sdfScene(R"({"type": "union", "children": [)" + children + "]}")),
                "/objects/0/shape/children/255: more than 256 SDF nodes in the scene");
}

TEST_F(HardeningTest, SdfScaleWhoseInverseIsNotAFloatIsRefused) {
  expectFailure("render " + scene("a.json", sdfScene(R"({"type": "sphere", "transform": {"scale": 1e-300}})")),
                "/objects/0/shape/transform/scale: must be in [1e-30, 1e30]");
  expectFailure("render " + scene("b.json", "{" + kImage + R"(, "objects": [{"type": "sphere", "transform": {"scale": [1, 1e31, 1]}}]})"),
                "/objects/0/transform/scale: component magnitudes must be in [1e-30, 1e30]");
}

TEST_F(HardeningTest, NumbersOutsideTheFloatRangeAreRefused) {
  expectFailure("render " + scene("a.json", "{" + kImage + R"(, "objects": [{"type": "sphere", "radius": 1e39}]})"),
                "/objects/0/radius: beyond the float range (magnitude at most 3.4e38), got 1e+39");
  expectFailure("render " + scene("b.json", "{" + kImage + R"(, "objects": [{"type": "sphere", "center": [0, -1e39, 0]}]})"),
                "/objects/0/center/1: beyond the float range");
  expectFailure("render " + scene("c.json", "{" + kImage + R"(, "objects": [{"type": "sphere"}],
                  "lights": [{"type": "point", "position": [0, 3, 0], "attenuation": [1e-300, 0, 0]}]})"),
                "/lights/0/attenuation/0: below the float range");
}

TEST_F(HardeningTest, WarnGridCountsDoNotWrap) {
  expectFailure("render " + scene("a.json", "{" + kImage + R"(, "objects": [{"type": "sphere"}],
                  "lights": [{"type": "warn", "position": [0, 3, 0], "direction": [0, -1, 0], "grid": [4294967297, 1]}]})"),
                "/lights/0/grid: expected [nx, ny], each an integer in [1, 64]");
}

TEST_F(HardeningTest, CorruptPlyFilesAreRefused) {
  struct Case {
    std::string name, text, message;
  };
  const Case cases[] = {
      {"index_out_of_range", ply(kTriangleHeader, "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"), "is out of range"},
      {"negative_index", ply(kTriangleHeader, "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), "is out of range"},
      {"header_only", ply(kTriangleHeader, ""), "PLY body truncated: the header declares 4 lines, the file has 0"},
      {"cut_in_header", "ply\nformat ascii 1.0\nelement vertex 3\nprop", "PLY header has no 'end_header'"},
      {"truncated_body", ply(kTriangleHeader, "0 0 0\n1 0"), "PLY body truncated"},
      {"huge_count", ply("element vertex 4000000000\nproperty float x\n", "0\n"), "PLY body truncated"},
      {"bad_count", ply("element vertex -3\nproperty float x\n", "0\n"), "has count '-3'"},
      // Found by the mesh fuzzer: Assimp reads an element without properties forever.
      {"element_without_properties", ply("element face 1\n", "x\n"), "PLY element 'face' has no properties"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    scene(c.name + ".ply", c.text);
    auto start = std::chrono::steady_clock::now();
    expectFailure("render " + scene(c.name + ".json", meshScene(c.name + ".ply")), c.message, 1, "", {".ply"});
    EXPECT_LT(seconds(start), 10.0);
  }
  // The good file renders: the checks refuse only what is broken.
  scene("good.ply", ply(kTriangleHeader, kTriangleBody));
  CliRun r = runCli("render " + scene("good.json", meshScene("good.ply")) + " -o " + (dir / "good.png").string());
  EXPECT_EQ(r.status, 0) << r.output;
  // A header line that is no PLY keyword (Blender 2.4 wrote "Created by ...", and the mesh fuzzer
  // found Assimp misreading such lines) is read as a comment, with a warning: the same triangle.
  scene("stray.ply", ply("Created by Blender3D 247 - www.blender.org, source file: \n" + std::string(kTriangleHeader),
                         kTriangleBody));
  r = runCli("render " + scene("stray.json", meshScene("stray.ply")) + " -o " + (dir / "stray.png").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("stray.ply: PLY header line 3 ('Created by Blender3D 247 - www.blender.o') is no PLY keyword: "
                          "read as a comment"),
            std::string::npos)
      << r.output;
  OIIO::ImageBuf a((dir / "good.png").string()), b((dir / "stray.png").string());
  EXPECT_EQ(OIIO::ImageBufAlgo::compare(a, b, 0.0f, 0.0f).nfail, 0u);
}

TEST_F(HardeningTest, GlbChunkLongerThanTheFileIsRefusedWithoutAllocatingIt) {
  std::string json = R"({"asset":{"version":"2.0"}})";
  while (json.size() % 4) json += ' ';
  auto le32 = [](uint32_t v) { return std::string{char(v), char(v >> 8), char(v >> 16), char(v >> 24)}; };
  std::string glb = "glTF" + le32(2) + le32(uint32_t(12 + 8 + json.size())) + le32(0xfffffff0u) + "JSON" + json;
  scene("claims.glb", glb);
  auto start = std::chrono::steady_clock::now();
  expectFailure("render " + scene("a.json", meshScene("claims.glb")),
                "claims.glb: binary glTF chunk at byte 12 claims 4294967280 bytes, past the end of the file", 1, "",
                {".glb"});
  EXPECT_LT(seconds(start), 10.0);
}

TEST_F(HardeningTest, MtlValuesAreChecked) {
  for (auto [line, message] : {std::pair{"Kd nan 0.5 0.5", "Kd (diffuse colour) must be a number in [0, 1e+06], got nan"},
                               std::pair{"Kd -1 0.5 0.5", "Kd (diffuse colour) must be a number in [0, 1e+06], got -1"},
                               std::pair{"d 7", "d (opacity) must be a number in [0, 1], got 7"},
                               std::pair{"d nan", "d (opacity) must be a number in [0, 1], got nan"}}) {
    SCOPED_TRACE(line);
    scene("m.mtl", std::string("newmtl paint\n") + line + "\n");
    scene("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl paint\nf 1 2 3\n");
    expectFailure("render " + scene("a.json", meshScene("m.obj")), "m.obj: material 'paint': " + std::string(message), 1,
                  "", {".obj", ".mtl"});
  }
}

TEST_F(HardeningTest, NanVertexNormalShadesTheTriangleFlat) {
  scene("n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan nan nan\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n");
  fs::path out = dir / "n.exr";
  CliRun r = runCli("render " + scene("a.json", meshScene("n.obj")) + " -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  OIIO::ImageBuf image(out.string());
  float centre[3];
  ASSERT_TRUE(image.read());
  // The camera looks at the triangle's middle (0.3, 0.3): lit by the light in front of it, as
  // with its face normal (0, 0, 1), not black.
  image.getpixel(8, 4, centre, 3);
  EXPECT_GT(centre[0], 0.2f);
  // And the user is told, naming the file.
  EXPECT_NE(r.output.find("n.obj: 1 vertex normal(s) NaN or infinite: their triangles are shaded flat"), std::string::npos)
      << r.output;
}

TEST_F(HardeningTest, TexelsPastTheHalfFloatRangeAreClampedNotBlack) {
  OIIO::ImageSpec spec(2, 2, 3, OIIO::TypeDesc::FLOAT);
  std::vector<float> bright(12, 1e6f);
  OIIO::ImageBuf texture(spec, bright.data());
  ASSERT_TRUE(texture.write((dir / "bright.exr").string()));
  std::string sceneText = "{" + kImage + R"(, "ambient": [1, 1, 1],
    "materials": {"t": {"color": 1, "ka": 1, "kd": 0, "texture": {"type": "image", "file": "bright.exr"}}},
    "objects": [{"type": "sphere", "material": "t"}]})";
  fs::path out = dir / "o.exr";
  CliRun r = runCli("render " + scene("a.json", sceneText) + " -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  OIIO::ImageBuf image(out.string());
  ASSERT_TRUE(image.read());
  float centre[3];
  image.getpixel(8, 4, centre, 3);
  EXPECT_NEAR(centre[0], 65504.0f, 1.0f) << "the half-float maximum, not infinity written as black";
}

TEST_F(HardeningTest, ACorruptTextureIsOneMessage) {
  // A PNG cut after its first chunks: libpng's own complaint is not printed besides ours.
  std::ifstream in(std::string(VKMARCH_TEST_SOURCE_DIR) + "/../scenes/textures/tiles.png", std::ios::binary);
  std::string png(std::istreambuf_iterator<char>(in), {});
  scene("cut.png", png.substr(0, 200));
  expectFailure("render " + scene("a.json", "{" + kImage + R"(, "materials": {"t": {"texture": {"type": "image", "file": "cut.png"}}},
                  "objects": [{"type": "sphere", "material": "t"}]})"),
                "a.json: /materials/t/texture/file: cannot read image", 1, "", {".png"});
}

TEST_F(HardeningTest, ATextureClaimingAHugeImageIsRefusedFromItsHeader) {
  // A 20-byte PNM file whose header claims 100000 x 100000 pixels (120 GB as float).
  scene("huge.ppm", "P6\n100000 100000\n255\nabc");
  auto start = std::chrono::steady_clock::now();
  expectFailure("render " + scene("a.json", "{" + kImage + R"(, "materials": {"t": {"texture": {"type": "image", "file": "huge.ppm"}}},
                  "objects": [{"type": "sphere", "material": "t"}]})"),
                "an image of 100000x100000x3 is past the limit", 1, "", {".ppm"});
  EXPECT_LT(seconds(start), 10.0);
}

// A texture the mesh file names that is there but cannot be read fails the render naming the object
// (a missing one is a warning: model_import_test.cpp).
TEST_F(HardeningTest, AMeshFilesTextureErrorNamesTheObject) {
  scene("m.mtl", "newmtl paint\nKd 1 1 1\nmap_Kd broken.png\n");
  scene("broken.png", "\x89PNG\r\n\x1a\n not really");
  scene("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl paint\nf 1/1 2/2 3/3\n");
  expectFailure("render " + scene("a.json", meshScene("m.obj")), "a.json: /objects/0/file: cannot read image", 1, "",
                {".obj", ".mtl", ".png"});
}

TEST_F(HardeningTest, LongOutputNamesWorkOrAreRefusedUpFront) {
  std::string sceneFile = scene("a.json", "{" + kImage + R"(, "objects": [{"type": "sphere"}]})");
  fs::path fits = dir / (std::string(250, 'n') + ".png");  // its temporary name is cut to fit
  CliRun r = runCli("render " + sceneFile + " -o " + fits.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(fits));
  fs::remove(fits);
  expectFailure("render " + sceneFile + " --stats " + (dir / (std::string(252, 's') + ".json")).string(),
                "file name longer than 255 bytes");
}

TEST_F(HardeningTest, OutputsNeverOverwriteEachOtherOrTheScene) {
  std::string sceneFile = scene("a.json", "{" + kImage + R"(, "objects": [{"type": "sphere"}]})");
  fs::path out = dir / "o.png";
  CliRun same = runCli("render " + sceneFile + " -o " + out.string() + " --stats " + out.string());
  EXPECT_EQ(same.status, 1);
  EXPECT_NE(same.output.find("--stats and --output name the same file"), std::string::npos) << same.output;
  CliRun sceneAsStats = runCli("render " + sceneFile + " -o " + out.string() + " --stats " + sceneFile);
  EXPECT_EQ(sceneAsStats.status, 1);
  EXPECT_NE(sceneAsStats.output.find("--stats would overwrite the scene file"), std::string::npos) << sceneAsStats.output;
  std::ifstream in(sceneFile);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}).substr(0, 10), "{\"image\": ") << "the scene is intact";
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(HardeningTest, CommandLineErrorsAreOneLineWithStatus1) {
  std::string sceneFile = scene("a.json", "{" + kImage + R"(, "objects": [{"type": "sphere"}]})");
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"--bogus", "vkmarch: error: The following argument was not expected: --bogus (see --help)"},
      {"--sdf-threshold 0", "--sdf-threshold: must be a finite number greater than 0, got 0"},
      {"--penumbra nan", "--penumbra: must be a finite number, 0 or more, got nan"},
      {"--min-contribution nan", "--min-contribution: must be a number from 0 to 1, got nan"},
      {"--light-cutoff inf", "--light-cutoff: must be a finite number, 0 or more, got inf"},
      {"--sdf-max-distance nan", "--sdf-max-distance: must be a finite number greater than 0, got nan"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    expectFailure("render " + sceneFile + " " + c.args, c.message);
  }
}

TEST_F(HardeningTest, NamesWithNewlinesCannotSplitAMessage) {
  expectFailure("render " + scene("a.json", "{" + kImage + R"(, "objects": [{"type": "sphere", "material": "x\nvkmarch: forged"}]})"),
                "unknown material 'x\\nvkmarch: forged'");
  expectFailure("render " + scene("b.json", "{" + kImage + R"(, "camera": {"fov\r\n": 40}})"), "/camera/fov\\r\\n: unknown field");
}

TEST_F(HardeningTest, AovStepsOnImagesTooShortForTheColourBarLabels) {
  std::string sceneFile = scene("a.json", sdfScene(R"({"type": "sphere"})"));
  for (int height : {1, 8, 35}) {
    SCOPED_TRACE(height);
    fs::path out = dir / ("o" + std::to_string(height) + ".png");
    CliRun r = runCli("render " + sceneFile + " --height " + std::to_string(height) + " --aov steps -o " + out.string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir / ("o" + std::to_string(height) + "_steps.png")));
  }
}

TEST_F(HardeningTest, ImagesPastMaxStorageBufferRangeRenderWithinTheDeviceLimits) {
  // 3840 x 2160: a 127 MiB accumulator, past lavapipe's 128 MiB maxStorageBufferRange with the
  // SDF step counts; reached by device address (validation is fatal in runCli).
  std::string sceneFile = scene("a.json", sdfScene(R"({"type": "sphere"})"));
  fs::path out = dir / "uhd.png";
  CliRun r = runCli("render " + sceneFile + " --width 4096 --height 2304 --stats - -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("output(addresses)"), std::string::npos) << r.output.substr(0, 2000);
  OIIO::ImageBuf image(out.string());
  ASSERT_TRUE(image.read());
  EXPECT_EQ(image.spec().width, 4096);
}

}  // namespace
}  // namespace vkm::test
