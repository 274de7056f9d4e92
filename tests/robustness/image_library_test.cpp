// The image library (OpenImageIO behind io/image_library.h) is a module the executable loads only
// when an image is read or written in a format libpng or vkmarch itself does not write: a command
// that touches none, or writes PNG, never maps OpenImageIO's ~260 shared libraries; one that writes
// EXR gets its images; a missing or broken module is one message naming it, exit 4 (internal),
// with no file left behind. PNGs written with libpng read back as written.
#include <gtest/gtest.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/png_file.h"
#include "support/cli_fixture.h"

namespace vkm::test {
namespace {

using ImageLibraryTest = CliFixture;

const std::string kScene = R"({"image": {"width": 16, "height": 8},
  "objects": [{"type": "sphere", "center": [0, 0, -3], "radius": 1}],
  "lights": [{"type": "point", "position": [2, 2, 0]}]})";

// Whether the dynamic loader mapped a shared object whose file name starts with `library`
// (LD_DEBUG=files lists each as "file=NAME" or, loaded by path, "file=/path/NAME").
bool loaded(const std::string& ldDebugOutput, const std::string& library) {
  for (size_t at = ldDebugOutput.find("file="); at != std::string::npos; at = ldDebugOutput.find("file=", at + 1)) {
    size_t end = ldDebugOutput.find_first_of(" \n", at);
    std::string name = ldDebugOutput.substr(at + 5, end == std::string::npos ? std::string::npos : end - at - 5);
    if (std::filesystem::path(name).filename().string().rfind(library, 0) == 0) return true;
  }
  return false;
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

std::string tail(const std::string& text) { return text.substr(text.size() > 4000 ? text.size() - 4000 : 0); }

TEST_F(ImageLibraryTest, AnExrRenderLoadsTheModulesOpenImageIOAndAPngRenderDoesNot) {
  std::string file = scene("s.json", kScene);
  CliRun exr = runCli("render " + file + " -o " + (dir / "s.exr").string(), "LD_DEBUG=files");
  ASSERT_EQ(exr.status, 0) << tail(exr.output);
  EXPECT_TRUE(loaded(exr.output, "libvkmarch_image_io"));
  EXPECT_TRUE(loaded(exr.output, "libOpenImageIO"));
  EXPECT_GT(std::filesystem::file_size(dir / "s.exr"), 0u);
  CliRun png = runCli("render " + file + " --alpha -o " + (dir / "s.png").string(), "LD_DEBUG=files");
  ASSERT_EQ(png.status, 0) << tail(png.output);
  EXPECT_FALSE(loaded(png.output, "libOpenImageIO")) << "a PNG render loaded OpenImageIO";
  auto in = OIIO::ImageInput::open((dir / "s.png").string());
  ASSERT_TRUE(in) << OIIO::geterror();
  EXPECT_EQ(in->spec().nchannels, 4);
  EXPECT_EQ(in->spec().get_string_attribute("oiio:ColorSpace"), "sRGB");
  EXPECT_EQ(in->spec().get_string_attribute("vkmarch:scene"), file);
}

// The PNG writer's samples: [0, 1] rounded to 8 or 16 bits, alpha stored as given (unassociated),
// the text as tEXt, and "oiio:ColorSpace" "sRGB" as the sRGB chunk OpenImageIO reads back.
TEST_F(ImageLibraryTest, PngSamplesAndTextReadBackAsWritten) {
  for (int bits : {8, 16}) {
    SCOPED_TRACE(bits);
    const float top = bits == 8 ? 255.0f : 65535.0f;
    vkm::FloatImage image(5, 3, 4);
    for (size_t i = 0; i < image.values.size(); ++i) image.values[i] = float((i * 37) % 256) / 255.0f;
    image.values[0] = -1.0f, image.values[1] = 2.0f, image.values[2] = std::nanf("");  // clamped; NaN is 0
    vkm::ImageFileSpec spec;
    spec.alphaChannel = 3;
    spec.format = bits == 8 ? vkm::SampleType::UInt8 : vkm::SampleType::UInt16;
    spec.text = {{"oiio:ColorSpace", "sRGB"}, {"vkmarch:scene", "a b.json"}};
    const std::string path = (dir / ("t" + std::to_string(bits) + ".png")).string();
    int created = 0;
    ASSERT_EQ(vkm::writePng(path, image, spec, [&] { ++created; }), "");
    EXPECT_EQ(created, 1);
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // the stored values, not re-associated
    auto in = OIIO::ImageInput::open(path, &config);
    ASSERT_TRUE(in) << OIIO::geterror();
    EXPECT_EQ(in->spec().get_string_attribute("oiio:ColorSpace"), "sRGB");
    EXPECT_EQ(in->spec().get_string_attribute("vkmarch:scene"), "a b.json");
    EXPECT_EQ(in->spec().format, bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16);
    std::vector<uint32_t> stored(image.values.size());
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT32, stored.data())) << in->geterror();
    const double toUint32 = 4294967295.0 / double(top);  // OpenImageIO scales the file's range to UINT32's
    for (size_t i = 0; i < stored.size(); ++i) {
      float v = std::isnan(image.values[i]) ? 0.0f : std::clamp(image.values[i], 0.0f, 1.0f);
      EXPECT_EQ(std::lround(stored[i] / toUint32), std::lround(v * top)) << i;
    }
  }
  vkm::FloatImage grey(2, 2, 1);
  EXPECT_NE(vkm::writePng((dir / "nowhere" / "x.png").string(), grey, {}, [] {}).find("cannot create the file"),
            std::string::npos);
}

TEST_F(ImageLibraryTest, AMissingModuleIsOneMessageNamingIt) {
  std::string file = scene("s.json", kScene);
  const std::string missing = (dir / "nowhere" / "libvkmarch_image_io.so").string();
  expectFailure("render " + file, "the image library libvkmarch_image_io.so is not installed (looked for " + missing + ")",
                4, "VKMARCH_IMAGE_LIBRARY=" + missing, {}, "out.exr");
}

TEST_F(ImageLibraryTest, AModuleThatIsNotASharedObjectIsOneMessageNamingIt) {
  std::string file = scene("s.json", kScene);
  std::string notModule = scene("fake.json", "{}");  // exists, but is no ELF file
  expectFailure("render " + file, "cannot load the image library " + notModule + ": ", 4,
                "VKMARCH_IMAGE_LIBRARY=" + notModule, {}, "out.exr");
}

}  // namespace
}  // namespace vkm::test
