// Known-answer renders: the classic model evaluated in closed form at chosen pixels.
#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <filesystem>

#include "io/image_writer.h"
#include "scene/scene_loader.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

class KnownAnswerTest : public ValidationGuard {};

// A plane facing a directional light at angle theta: every pixel is C (k_a I_a + k_d I cos theta).
TEST_F(KnownAnswerTest, PlaneUnderDirectionalLightIsUniform) {
  const double theta = 0.6;  // radians between the normal and the light
  std::string dir = "[" + std::to_string(std::sin(theta)) + ", " + std::to_string(-std::cos(theta)) + ", 0]";
  SceneDesc scene = parseScene(R"({
    "image": {"width": 96, "height": 64},
    "camera": {"position": [0, 5, 0.001], "look_at": [0, 0, 0], "fov": 60},
    "ambient": [0.2, 0.3, 0.4],
    "materials": {"m": {"color": [0.9, 0.6, 0.3], "ka": 0.5, "kd": 0.7, "ks": 0}},
    "objects": [{"type": "plane", "normal": [0, 1, 0], "material": "m"}],
    "lights": [{"type": "directional", "direction": )" + dir + R"(, "intensity": [1.0, 0.8, 0.5]}]
  })", "<test>");
  for (Precision precision : {Precision::Float, Precision::Double}) {
    // Through the EXR writer and back: linear float end to end.
    std::string path = (std::filesystem::temp_directory_path() / "vkmarch-known-answer.exr").string();
    writeImage(path, renderScene(scene, precision));
    OIIO::ImageBuf exr(path);
    ASSERT_TRUE(exr.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << exr.geterror();
    glm::dvec3 c(0.9, 0.6, 0.3), ia(0.2, 0.3, 0.4), il(1.0, 0.8, 0.5);
    glm::dvec3 want = c * (0.5 * ia + 0.7 * il * std::cos(theta));
    double worst = 0;
    for (int y = 0; y < exr.spec().height; ++y)
      for (int x = 0; x < exr.spec().width; ++x)
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(double(exr.getchannel(x, y, 0, k)) - want[k]));
    EXPECT_LT(worst, 1e-5) << (precision == Precision::Double ? "double" : "float");
    std::filesystem::remove(path);
  }
}

// A sphere under an attenuated point light, at chosen pixels, for several (a0, a1, a2).
TEST_F(KnownAnswerTest, SphereUnderAttenuatedPointLight) {
  const glm::dvec3 center(0, 0, 0), lightPos(2.0, 3.0, 4.0), color(0.8, 0.5, 0.2), il(2.0, 1.5, 1.0), ia(0.1);
  const double r = 1.0, ka = 0.3, kd = 0.6, ks = 0.4, n = 25;
  for (glm::dvec3 att : {glm::dvec3(1, 0, 0), glm::dvec3(0.5, 0.25, 0), glm::dvec3(0.2, 0.1, 0.05), glm::dvec3(1, -0.5, 0.2)}) {
    auto num = [](glm::dvec3 v) {
      return "[" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + "]";
    };
    SceneDesc scene = parseScene(R"({
      "image": {"width": 80, "height": 60},
      "camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 45},
      "background": 0, "ambient": 0.1,
      "materials": {"m": {"color": [0.8, 0.5, 0.2], "ka": 0.3, "kd": 0.6, "ks": 0.4, "shininess": 25}},
      "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}],
      "lights": [{"type": "point", "position": [2, 3, 4], "intensity": [2, 1.5, 1], "attenuation": )" + num(att) + "}]}",
                                 "<test>");
    RenderedImage image = renderScene(scene);
    int checked = 0;
    for (uint32_t y = 5; y < 60; y += 7)
      for (uint32_t x = 5; x < 80; x += 7) {
        Ray3 ray = cameraRay(scene, x, y);
        glm::dvec3 f = ray.origin - center;
        double b = glm::dot(f, ray.direction), c = glm::dot(f, f) - r * r, disc = b * b - c;
        glm::dvec3 want(0);
        if (disc > 1e-3) {  // clear of the silhouette
          glm::dvec3 p = ray.origin + (-b - std::sqrt(disc)) * ray.direction;
          glm::dvec3 nrm = glm::normalize(p - center), toL = lightPos - p;
          double d = glm::length(toL);
          glm::dvec3 l = toL / d, v = -ray.direction;
          double nl = glm::dot(nrm, l);
          want = color * ka * ia;
          if (nl > 0) {
            double rv = std::max(0.0, glm::dot(2 * nl * nrm - l, v));
            double fatt = 1.0 / (att.x + att.y * d + att.z * d * d);
            want += fatt * il * (color * kd * nl + glm::dvec3(ks * std::pow(rv, n)));
          }
        } else if (disc > -1e-3) {
          continue;  // silhouette pixel: either answer is right
        }
        glm::dvec3 got = pixel(image, x, y);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 1e-4 * std::max(1.0, want[k])) << x << "," << y;
        ++checked;
      }
    EXPECT_GT(checked, 40);
  }
}

// Shadows: a disk above a plane under a slanted distant light. The camera looks straight down;
// pixel (26, 16) sees the plane at x ~ 0.97 inside the disk's shadow (ambient only), pixel (6, 16)
// sees x ~ -0.97 in full light: k_a I_a + k_d I cos 45.
TEST_F(KnownAnswerTest, ShadowedPointGetsAmbientOnly) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 33, "height": 33},
    "camera": {"position": [0, 6, 0.0001], "look_at": [0, 0, 0], "fov": 30},
    "ambient": 0.5,
    "materials": {"m": {"color": [1, 1, 1], "ka": 0.2, "kd": 0.8, "ks": 0}},
    "objects": [{"type": "plane", "material": "m"}, {"type": "disk", "center": [0, 1, 0], "radius": 0.5, "material": "m"}],
    "lights": [{"type": "directional", "direction": [1, -1, 0], "intensity": 1}]
  })", "<test>");
  RenderedImage image = renderScene(scene);
  EXPECT_NEAR(pixel(image, 26, 16).x, 0.2 * 0.5, 1e-6);
  EXPECT_NEAR(pixel(image, 6, 16).x, 0.2 * 0.5 + 0.8 * std::sqrt(0.5), 1e-5);
  scene.lights[0].castsShadows = false;
  RenderedImage unshadowed = renderScene(scene);
  EXPECT_NEAR(pixel(unshadowed, 26, 16).x, 0.2 * 0.5 + 0.8 * std::sqrt(0.5), 1e-5);
}

TEST_F(KnownAnswerTest, SamplesAreCountedAndDeterministic) {
  SceneDesc scene = loadScene(sourcePath("../scenes/spheres.json"));
  scene.width = 64;
  scene.height = 36;
  FrameStats a, b;
  RenderedImage first = renderScene(scene, Precision::Float, 4, &a);
  RenderedImage second = renderScene(scene, Precision::Float, 4, &b);
  EXPECT_EQ(first.rgb, second.rgb);
  EXPECT_EQ(a.primaryRays, 64u * 36u * 4u);
  EXPECT_EQ(a.secondaryRays, b.secondaryRays);
  EXPECT_GT(a.secondaryRays, 0u);
  EXPECT_LE(a.secondaryRays, a.primaryRays);  // one light: at most one shadow ray a sample
  EXPECT_EQ(a.nonFiniteSamples, 0u);
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

// Progressive accumulation (the preview's) ends exactly where a batch render of all samples does.
TEST_F(KnownAnswerTest, ProgressiveSamplesEqualTheOneShotRender) {
  SceneDesc scene = loadScene(sourcePath("../scenes/default.json"));
  scene.width = 80;
  scene.height = 45;
  scene.samplesPerPixel = 6;
  RenderSettings settings;
  Renderer renderer(gpu(), scene, settings);
  RenderedImage oneShot = renderer.render();
  // One sample a pass adds in the one-shot loop's order: bit for bit.
  RenderedImage progressive;
  for (uint32_t s = 0; s < 6; ++s) progressive = renderer.renderSamples(s, s + 1);
  EXPECT_EQ(progressive.rgb, oneShot.rgb);
  // Two a pass groups the float sums differently: equal to rounding.
  for (uint32_t s = 0; s < 6; s += 2) progressive = renderer.renderSamples(s, s + 2);
  for (size_t i = 0; i < oneShot.rgb.size(); ++i)
    ASSERT_NEAR(progressive.rgb[i], oneShot.rgb[i], 1e-6f * std::max(1.0f, oneShot.rgb[i])) << i;
  RenderedImage partial = renderer.renderSamples(0, 1);
  EXPECT_NE(partial.rgb, oneShot.rgb);  // one sample is not yet the converged image
}

}  // namespace
}  // namespace vkm::test
