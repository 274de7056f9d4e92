// The image library (OpenImageIO behind io/image_library.h) is a module the executable loads only
// when an image is read or written: a command that touches none never maps OpenImageIO's ~260
// shared libraries, one that does gets its images, and a missing or broken module is one message
// naming it, exit 4 (internal), with no file left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli_fixture.h"

namespace vkm::test {
namespace {

using ImageLibraryTest = CliFixture;

const std::string kScene = R"({"image": {"width": 16, "height": 8},
  "objects": [{"type": "sphere", "center": [0, 0, -3], "radius": 1}],
  "lights": [{"type": "point", "position": [2, 2, 0]}]})";

// The shared objects the dynamic loader mapped (LD_DEBUG=files lists each as "file=NAME").
bool loaded(const std::string& ldDebugOutput, const std::string& library) {
  return ldDebugOutput.find("file=" + library) != std::string::npos;
}

TEST_F(ImageLibraryTest, CommandsWithoutImagesNeverLoadOpenImageIO) {
  CliRun version = runCli("--version", "LD_DEBUG=files");
  ASSERT_EQ(version.status, 0) << version.output;
  EXPECT_FALSE(loaded(version.output, "libOpenImageIO")) << "--version loaded OpenImageIO";
  EXPECT_FALSE(loaded(version.output, "libvkmarch_image_io")) << "--version loaded the image module";
  // Parsing and checking a scene that does not exist touches no image either.
  CliRun bad = runCli("render " + (dir / "missing.json").string() + " -o " + (dir / "x.png").string(), "LD_DEBUG=files");
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_FALSE(loaded(bad.output, "libOpenImageIO"));
}

TEST_F(ImageLibraryTest, ARenderLoadsTheModuleAndWritesItsImage) {
  std::string file = scene("s.json", kScene);
  CliRun r = runCli("render " + file + " -o " + (dir / "s.png").string(), "LD_DEBUG=files");
  ASSERT_EQ(r.status, 0) << r.output.substr(r.output.size() > 4000 ? r.output.size() - 4000 : 0);
  EXPECT_TRUE(loaded(r.output, "libOpenImageIO"));
  EXPECT_TRUE(std::filesystem::file_size(dir / "s.png") > 0);
}

TEST_F(ImageLibraryTest, AMissingModuleIsOneMessageNamingIt) {
  std::string file = scene("s.json", kScene);
  const std::string missing = (dir / "nowhere" / "libvkmarch_image_io.so").string();
  expectFailure("render " + file, "the image library libvkmarch_image_io.so is not installed (looked for " + missing + ")",
                4, "VKMARCH_IMAGE_LIBRARY=" + missing);
}

TEST_F(ImageLibraryTest, AModuleThatIsNotASharedObjectIsOneMessageNamingIt) {
  std::string file = scene("s.json", kScene);
  std::string notModule = scene("fake.json", "{}");  // exists, but is no ELF file
  expectFailure("render " + file, "cannot load the image library " + notModule + ": ", 4,
                "VKMARCH_IMAGE_LIBRARY=" + notModule);
}

}  // namespace
}  // namespace vkm::test
