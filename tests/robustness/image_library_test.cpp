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
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/image_library.h"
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

// A PNG of every 8-bit level (grey, or RGB with the levels rotated in G and B), written by
// vkmarch's libpng writer.
std::string levelsPng(const std::filesystem::path& dir, int channels, vkm::SampleType format, bool alpha = false) {
  const int n = channels + (alpha ? 1 : 0);
  vkm::FloatImage image(64, 4, n);
  for (size_t p = 0; p < image.pixels(); ++p)
    for (size_t c = 0; c < size_t(n); ++c) image.values[p * size_t(n) + c] = float((p + 85 * c) % 256) / 255.0f;
  vkm::ImageFileSpec spec;
  spec.format = format;
  spec.alphaChannel = alpha ? n - 1 : -1;
  spec.text = {{"oiio:ColorSpace", "sRGB"}};
  const std::string path = (dir / ("levels" + std::to_string(n) + (format == vkm::SampleType::UInt8 ? "" : "w") + ".png")).string();
  EXPECT_EQ(vkm::writePng(path, image, spec, [] {}), "");
  return path;
}

// 8-bit PNGs without alpha are decoded by libpng, not the image library, to the same linear
// values: from a file and from memory (a model's embedded image), every level.
TEST_F(ImageLibraryTest, LibpngDecodesEightBitPngsAsTheImageLibraryDoes) {
  const vkm::ImageReadLimits limits{1024, uint64_t(1) << 24};
  for (int channels : {1, 3}) {
    SCOPED_TRACE(channels);
    const std::string path = levelsPng(dir, channels, vkm::SampleType::UInt8);
    vkm::FloatImage ours, theirs, fromMemory;
    ASSERT_TRUE(vkm::readPngLinear(path, {}, limits, ours));
    ASSERT_EQ(vkm::imageLibrary().readLinear(path, {}, limits, theirs), "");
    ASSERT_EQ(ours.channels, theirs.channels);
    ASSERT_EQ(ours.width, theirs.width);
    ASSERT_EQ(ours.height, theirs.height);
    // The exact sRGB curve in float; OpenImageIO's decoding takes a fast pow, within 2e-5 of it
    // (a twentieth of the half floats the textures are stored in).
    double worstExact = 0, worstLibrary = 0;
    for (size_t i = 0; i < ours.values.size(); ++i) {
      const size_t pixel = i / size_t(channels), channel = i % size_t(channels);
      const double level = double((pixel + 85 * channel) % 256) / 255.0;  // as levelsPng wrote it
      const double exact = level <= 0.04045 ? level / 12.92 : std::pow((level + 0.055) / 1.055, 2.4);
      const double scale = std::max(1e-3, exact);
      worstExact = std::max(worstExact, std::abs(double(ours.values[i]) - exact) / scale);
      worstLibrary = std::max(worstLibrary, std::abs(double(ours.values[i]) - double(theirs.values[i])) / scale);
    }
    EXPECT_LE(worstExact, 1e-6) << "relative difference to the sRGB curve (a few float roundings)";
    EXPECT_LE(worstLibrary, 2e-5) << "relative difference to OpenImageIO's decoding";
    std::ifstream in(path, std::ios::binary);
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_TRUE(vkm::readPngLinear("embedded.png", bytes, limits, fromMemory));
    EXPECT_EQ(fromMemory.values, ours.values);
    bytes.resize(bytes.size() / 2);  // cut short: refused, left to the image library
    EXPECT_FALSE(vkm::readPngLinear("embedded.png", bytes, limits, fromMemory));
  }
}

// What libpng's reader leaves to the image library: 16 bits, alpha, files past the limits, files
// that are not PNGs or do not exist. `out` stays as it was.
TEST_F(ImageLibraryTest, LibpngLeavesOtherImagesToTheImageLibrary) {
  const vkm::ImageReadLimits limits{1024, uint64_t(1) << 24};
  vkm::FloatImage out(1, 1, 1);
  EXPECT_FALSE(vkm::readPngLinear(levelsPng(dir, 3, vkm::SampleType::UInt16), {}, limits, out));
  EXPECT_FALSE(vkm::readPngLinear(levelsPng(dir, 3, vkm::SampleType::UInt8, /* alpha= */ true), {}, limits, out));
  EXPECT_FALSE(vkm::readPngLinear(levelsPng(dir, 1, vkm::SampleType::UInt8), {}, {32, uint64_t(1) << 24}, out));
  EXPECT_FALSE(vkm::readPngLinear(levelsPng(dir, 1, vkm::SampleType::UInt8), {}, {1024, 1000}, out));
  EXPECT_FALSE(vkm::readPngLinear(scene("not.png", "{}"), {}, limits, out));
  EXPECT_FALSE(vkm::readPngLinear((dir / "missing.png").string(), {}, limits, out));
  EXPECT_EQ(out.width, 1);
  EXPECT_EQ(out.values.size(), 1u);
}

// A scene with an 8-bit PNG texture, rendered to PNG, never maps OpenImageIO.
TEST_F(ImageLibraryTest, APngTexturedSceneRenderedToPngDoesNotLoadOpenImageIO) {
  const std::string texture = levelsPng(dir, 3, vkm::SampleType::UInt8);
  std::string file = scene("t.json", R"({"image": {"width": 16, "height": 8},
    "materials": {"m": {"texture": {"type": "image", "file": ")" + texture + R"("}}},
    "objects": [{"type": "sphere", "center": [0, 0, -3], "radius": 1, "material": "m"}],
    "lights": [{"type": "point", "position": [2, 2, 0]}]})");
  CliRun png = runCli("render " + file + " -o " + (dir / "t.png").string(), "LD_DEBUG=files");
  ASSERT_EQ(png.status, 0) << tail(png.output);
  EXPECT_FALSE(loaded(png.output, "libOpenImageIO")) << "a PNG texture loaded OpenImageIO";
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
