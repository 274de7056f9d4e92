// Bad input through the CLI, as a user meets it: one clear message, a non-zero exit status, no
// output file left behind, never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/cli_fixture.h"

namespace {

namespace fs = std::filesystem;

using vkm::test::CliRun;
CliRun run(const std::string& args, const std::string& env = "") { return vkm::test::runCli(args, env); }

using BadInputTest = vkm::test::CliFixture;

const char* kGood = R"({"image": {"width": 16, "height": 8}, "objects": [{"type": "sphere"}]})";

TEST_F(BadInputTest, MissingFile) { expectFailure("render " + (dir / "nope.json").string(), "nope.json: cannot read file: No such file"); }

TEST_F(BadInputTest, DirectoryInsteadOfFile) { expectFailure("render " + dir.string(), "is a directory"); }

TEST_F(BadInputTest, MalformedJson) {
  expectFailure("render " + scene("a.json", "{\n \"objects\": [\n}"), "a.json: malformed JSON: parse error at line 3, column 1");
}

TEST_F(BadInputTest, UnknownFieldSuggestsNearest) {
  expectFailure("render " + scene("a.json", R"({"camera": {"fvo": 40}})"), "a.json: /camera/fvo: unknown field; did you mean 'fov'?");
}

TEST_F(BadInputTest, WrongType) {
  expectFailure("render " + scene("a.json", R"({"objects": [{"type": "sphere", "radius": "big"}]})"),
                "/objects/0/radius: expected a number, got a string");
}

TEST_F(BadInputTest, OutOfRangeValues) {
  expectFailure("render " + scene("a.json", R"({"objects": [{"type": "sphere", "radius": -2}]})"),
                "/objects/0/radius: must be greater than 0, got -2");
  expectFailure("render " + scene("b.json", R"({"camera": {"fov": 0}})"), "/camera/fov: must be in (0, 180) degrees, got 0");
  expectFailure("render " + scene("c.json", R"({"lights": [{"type": "directional", "direction": [0, 0, 0]}]})"),
                "/lights/0/direction: a direction must have non-zero length");
  expectFailure("render " + scene("d.json", R"({"lights": [{"type": "point", "position": [0, 1, 0], "attenuation": [0, 1, 0]}]})"),
                "/lights/0/attenuation: a0 + a1*d + a2*d^2 must be positive for every distance d >= 0");
  expectFailure("render " + scene("e.json", R"({"objects": [{"type": "sphere", "center": [1e400, 0, 0]}]})"),
                "number overflow parsing '1e400' (numbers must be finite)");
}

TEST_F(BadInputTest, UnknownMaterial) {
  expectFailure("render " + scene("a.json", R"({"materials": {"red": {}}, "objects": [{"type": "sphere", "material": "rd"}]})"),
                "/objects/0/material: unknown material 'rd'; did you mean 'red'?");
}

TEST_F(BadInputTest, UnsupportedOutputExtension) {
  CliRun r = run("render " + scene("a.json", kGood) + " -o " + (dir / "out.bmpx").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("unsupported output format '.bmpx'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out.bmpx"));
}

TEST_F(BadInputTest, MissingOutputFolder) {
  CliRun r = run("render " + scene("a.json", kGood) + " -o " + (dir / "no" / "out.png").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
}

TEST_F(BadInputTest, ImageSizeZeroOrPastDeviceLimits) {
  expectFailure("render " + scene("a.json", R"({"image": {"width": 0}})"), "/image/width: must be in [1, 32768], got 0");
  // lavapipe's maxImageDimension2D is 16384; GPUs are similar. Checked before any allocation.
  expectFailure("render " + scene("b.json", R"({"image": {"width": 32768, "height": 8}})"), "exceeds the device's limit", 3);
  CliRun r = run("render " + scene("c.json", kGood) + " --width 0 -o " + (dir / "o.png").string());
  EXPECT_NE(r.status, 0);
  EXPECT_FALSE(fs::exists(dir / "o.png"));
}

TEST_F(BadInputTest, NoVulkanDeviceSaysHowToInstallLavapipe) {
  expectFailure("render " + scene("a.json", kGood), "mesa-vulkan-drivers", 3,
                "VKMARCH_VALIDATION=0 VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json");
}

TEST_F(BadInputTest, GoodSceneWritesExactlyOneFile) {
  fs::path out = dir / "good.exr";
  CliRun r = run("render " + scene("a.json", kGood) + " -o " + out.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(out));
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2u);  // the scene and the image: no temporary left
}

}  // namespace
