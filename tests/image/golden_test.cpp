// Golden images: every shipped scene rendered at a reduced size and compared with OpenImageIO to
// a stored reference (tests/references/NAME.exr). Tolerance: a pixel fails when it differs by more
// than 2e-3 (absolute, linear); the test fails when more than 0.05% of pixels fail or any differs
// by more than 0.05. A failure writes the image, the reference and their difference next to the
// build. VKMARCH_UPDATE_REFERENCES=1 rewrites the references instead (an explicit act, reviewed in
// the diff); each records the device and driver that produced it.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cstdlib>
#include <filesystem>

#include "io/image_writer.h"
#include "scene/scene_loader.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

constexpr double kPixelTolerance = 2e-3;
constexpr double kFailTolerance = 0.05;
constexpr double kOutlierFraction = 5e-4;

class GoldenTest : public ValidationGuard, public ::testing::WithParamInterface<std::string> {};

TEST_P(GoldenTest, MatchesReference) {
  std::string name = GetParam();
  std::string scenePath = sourcePath("../scenes/" + name + ".json");
  SceneDesc scene = loadScene(scenePath);
  // A quarter of the shipped size keeps the suite quick; 2 spp where the scene asks for more.
  scene.width = std::max(32u, scene.width / 4);
  scene.height = std::max(18u, scene.height / 4);
  RenderedImage image = renderScene(scene, Precision::Float, std::min(scene.samplesPerPixel, 2u));
  std::string reference = sourcePath("references/" + name + ".exr");
  std::filesystem::path outDir = std::filesystem::current_path() / "golden-failures";

  const char* update = std::getenv("VKMARCH_UPDATE_REFERENCES");
  if (update && std::string(update) == "1") {
    // The reference records what produced it: a failure on another driver reads as such.
    OIIO::ImageSpec refSpec(int(image.width), int(image.height), 3, OIIO::TypeDesc::FLOAT);
    refSpec.attribute("vkmarch:device", gpu().info().name);
    refSpec.attribute("vkmarch:driver", gpu().info().driverInfo);
    refSpec.attribute("vkmarch:settings", "float, " + std::to_string(std::min(scene.samplesPerPixel, 2u)) + " spp, " +
                                              std::to_string(image.width) + "x" + std::to_string(image.height));
    OIIO::ImageBuf out(refSpec, image.rgb.data());
    ASSERT_TRUE(out.write(reference)) << out.geterror();
    GTEST_SKIP() << "reference written: " << reference;
  }
  ASSERT_TRUE(std::filesystem::exists(reference)) << reference << " is missing; run with VKMARCH_UPDATE_REFERENCES=1";
  OIIO::ImageBuf ref(reference);
  ASSERT_TRUE(ref.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << ref.geterror();
  OIIO::ImageSpec spec(int(image.width), int(image.height), 3, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf got(spec, image.rgb.data());
  ASSERT_EQ(ref.spec().width, spec.width);
  ASSERT_EQ(ref.spec().height, spec.height);
  auto result = OIIO::ImageBufAlgo::compare(got, ref, float(kFailTolerance), float(kPixelTolerance));
  double total = double(spec.width) * spec.height;
  bool ok = result.nfail == 0 && double(result.nwarn) <= kOutlierFraction * total;
  if (!ok) {
    std::filesystem::create_directories(outDir);
    writeImage((outDir / (name + "-image.exr")).string(), image);
    ref.write((outDir / (name + "-reference.exr")).string());
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(got, ref);
    diff.write((outDir / (name + "-difference.exr")).string());
  }
  std::string producedBy = ref.spec().get_string_attribute("vkmarch:driver", "an unrecorded driver");
  EXPECT_TRUE(ok) << name << " (reference from " << producedBy << ", this run on " << gpu().info().driverInfo
                  << "): " << result.nwarn << " pixels over " << kPixelTolerance << ", " << result.nfail
                  << " over " << kFailTolerance << ", max error " << result.maxerror << " at (" << result.maxx << ", "
                  << result.maxy << "); images written to " << outDir;
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenTest,
                         ::testing::Values("default", "spheres", "sphere", "plane", "box", "disk", "cylinder", "cone", "capsule",
                                           "transforms", "spot", "warn", "reflection", "refraction", "fresnel",
                                           "textures", "whitted", "sdf", "sdf_showcase", "mesh", "mixed", "room"),
                         [](const auto& param) { return param.param; });

}  // namespace
}  // namespace vkm::test
