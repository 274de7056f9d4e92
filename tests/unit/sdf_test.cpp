// Signed-distance objects, on the device through the scene's generated code: distances against
// the formulas (exact primitives to 1e-5), the Lipschitz bound for every node and operation, the
// ellipsoid never overestimating, a traced SDF sphere against the analytic one, and a graceful step
// limit.
#include <cmath>
#include <random>

#include "scene/scene_loader.h"
#include "scene/sdf.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

class SdfTest : public ValidationGuard {};

SceneDesc sdfScene(const std::string& shape, const std::string& quality = "") {
  return parseScene(R"({"objects": [{"type": "sdf", "shape": )" + shape + "}]" + quality + "}", "<test>");
}

std::vector<glm::dvec3> randomPoints(uint32_t seed, size_t n, double extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<glm::dvec3> points;
  for (size_t i = 0; i < n; ++i) points.push_back({u(rng), u(rng), u(rng)});
  return points;
}

const std::vector<std::pair<std::string, std::string>>& exactShapes() {
  static const std::vector<std::pair<std::string, std::string>> shapes = {
      {"sphere", R"({"type": "sphere", "radius": 0.8, "transform": {"translate": [0.2, -0.1, 0.3]}})"},
      {"box", R"({"type": "box", "size": [1.2, 0.6, 0.9], "transform": {"rotate": [20, 30, 0]}})"},
      {"round_box", R"({"type": "round_box", "size": [1.2, 0.8, 1.0], "radius": 0.15})"},
      {"torus", R"({"type": "torus", "major": 0.9, "minor": 0.3, "transform": {"rotate": [45, 0, 10], "scale": 1.3}})"},
      {"capsule", R"({"type": "capsule", "a": [-0.5, -0.3, 0], "b": [0.6, 0.4, 0.2], "radius": 0.3})"},
      {"cylinder", R"({"type": "cylinder", "radius": 0.5, "height": 1.4, "round": 0.05})"},
      {"plane", R"({"type": "plane", "normal": [0.2, 1, 0.1], "offset": -0.3})"},
      {"smooth_union", R"({"type": "smooth_union", "k": 0.5, "children": [{"type": "sphere", "radius": 0.6},
                           {"type": "box", "size": 0.8, "transform": {"translate": [0.7, 0, 0]}}]})"},
      {"subtraction", R"({"type": "subtraction", "children": [{"type": "box", "size": 1.4}, {"type": "sphere", "radius": 0.9}]})"},
      {"onion", R"({"type": "sphere", "radius": 0.9, "onion": 0.1})"},
  };
  return shapes;
}

TEST_F(SdfTest, DistancesMatchTheFormulas) {
  for (const auto& [name, shape] : exactShapes()) {
    SceneDesc scene = sdfScene(shape);
    std::vector<glm::dvec3> points = randomPoints(7, 500, 2.0);
    for (Precision p : {Precision::Float, Precision::Double}) {
      std::vector<double> got = probeSdf(scene, 0, points, p);
      double tolerance = p == Precision::Double ? 1e-12 : 1e-5;
      for (size_t i = 0; i < points.size(); ++i)
        ASSERT_NEAR(got[i], evaluateSdf(scene.sdfObjects[0].root, points[i]), tolerance) << name << " point " << i;
    }
  }
  // And the formulas themselves against plain geometry at a few points.
  SceneDesc sphere = sdfScene(R"({"type": "sphere", "radius": 1, "transform": {"translate": [1, 0, 0]}})");
  EXPECT_NEAR(evaluateSdf(sphere.sdfObjects[0].root, {3, 0, 0}), 1.0, 1e-15);
  SceneDesc box = sdfScene(R"({"type": "box", "size": 2})");
  EXPECT_NEAR(evaluateSdf(box.sdfObjects[0].root, {2, 2, 0}), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(evaluateSdf(box.sdfObjects[0].root, {0.5, 0, 0}), -0.5, 1e-15);
}

// |f(a) - f(b)| <= |a - b| for every node, the bounds and the smooth operations included.
TEST_F(SdfTest, EveryNodeIsOneLipschitz) {
  std::vector<std::string> shapes;
  for (const auto& [name, shape] : exactShapes()) shapes.push_back(shape);
  shapes.push_back(R"({"type": "cone", "radius": 0.6, "height": 1.2})");
  shapes.push_back(R"({"type": "hex_prism", "radius": 0.5, "height": 1.0})");
  shapes.push_back(R"({"type": "ellipsoid", "radii": [1.2, 0.5, 0.8]})");
  shapes.push_back(R"({"type": "smooth_intersection", "k": 0.3, "children": [{"type": "sphere"}, {"type": "box", "size": 1.5}]})");
  shapes.push_back(R"({"type": "smooth_subtraction", "k": 0.3, "children": [{"type": "box", "size": 1.5}, {"type": "sphere", "radius": 0.7}]})");
  for (const std::string& shape : shapes) {
    SceneDesc scene = sdfScene(shape);
    std::vector<glm::dvec3> a = randomPoints(11, 600, 2.0), b = a;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (glm::dvec3& p : b) p += glm::dvec3(u(rng), u(rng), u(rng));
    std::vector<double> fa = probeSdf(scene, 0, a, Precision::Double), fb = probeSdf(scene, 0, b, Precision::Double);
    for (size_t i = 0; i < a.size(); ++i)
      ASSERT_LE(std::abs(fa[i] - fb[i]), glm::length(a[i] - b[i]) * (1 + 1e-9) + 1e-12) << shape << " pair " << i;
  }
}

// The ellipsoid's distance is a bound: never more than the distance to the nearest surface point.
TEST_F(SdfTest, EllipsoidBoundNeverOverestimates) {
  glm::dvec3 radii(1.2, 0.5, 0.8);
  SceneDesc scene = sdfScene(R"({"type": "ellipsoid", "radii": [1.2, 0.5, 0.8]})");
  std::vector<glm::dvec3> points = randomPoints(3, 300, 2.5);
  std::vector<double> got = probeSdf(scene, 0, points, Precision::Double);
  for (size_t i = 0; i < points.size(); ++i) {
    glm::dvec3 p = points[i];
    bool inside = glm::length(p / radii) < 1;
    double nearest = 1e30;  // over a dense sampling of the surface: at least the true distance
    for (int a = 0; a <= 180; ++a)
      for (int b = 0; b < 360; ++b) {
        double th = glm::radians(double(a)), ph = glm::radians(double(b));
        glm::dvec3 s = radii * glm::dvec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
        nearest = std::min(nearest, glm::length(p - s));
      }
    if (inside) EXPECT_LT(got[i], 0.0) << i;
    else EXPECT_LE(got[i], nearest + 1e-9) << i;
  }
}

// A sphere traced as an SDF and the analytic sphere agree on hits within the hit threshold.
TEST_F(SdfTest, TracedSphereMatchesTheAnalyticSphere) {
  SceneDesc scene = sdfScene(R"({"type": "sphere", "radius": 1})", R"(, "quality": {"sdf_threshold": 1e-4})");
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Ray3> rays;
  for (int i = 0; i < 400; ++i) {
    glm::dvec3 o = 5.0 * glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    rays.push_back({o, glm::normalize(1.3 * glm::dvec3(u(rng), u(rng), u(rng)) - o)});
  }
  std::vector<ProbeResult> got = probe(scene, rays, Precision::Float);
  int hits = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    double b = glm::dot(rays[i].origin, rays[i].direction), c = glm::dot(rays[i].origin, rays[i].origin) - 1;
    double disc = b * b - c;
    if (std::abs(disc) < 1e-2) continue;  // grazing: either answer is right
    ASSERT_EQ(got[i].hit, disc > 0) << i;
    if (disc <= 0) continue;
    double t = -b - std::sqrt(disc);
    EXPECT_LE(got[i].t, t + 1e-5) << i;                 // the march stops in front of the surface ...
    EXPECT_GE(got[i].t, t - 1e-4 * t * 1.01 - 1e-5) << i;  // ... within the threshold
    EXPECT_GT(glm::dot(got[i].normal, glm::normalize(rays[i].origin + got[i].t * rays[i].direction)), 0.999) << i;
    ++hits;
  }
  EXPECT_GT(hits, 100);
}

TEST_F(SdfTest, StepLimitIsGraceful) {
  SceneDesc scene = loadScene(sourcePath("../scenes/sdf.json"));
  scene.width = 96;
  scene.height = 54;
  scene.quality.sdfMaxSteps = 2;  // far too few: most rays end at the limit
  FrameStats stats;
  RenderedImage image = renderScene(scene, Precision::Float, 1, &stats);
  EXPECT_EQ(stats.nonFiniteSamples, 0u);
  for (float v : image.rgb) ASSERT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

// Over-relaxed tracing finds what plain tracing finds, thin features included.
TEST_F(SdfTest, OverRelaxationMissesNoThinFeature) {
  std::string scene = R"({
    "image": {"width": 96, "height": 64},
    "camera": {"position": [0, 1.2, 4], "look_at": [0, 0.3, 0], "fov": 40},
    "ambient": 1, "background": 0,
    "materials": {"m": {"color": 1, "ka": 1, "kd": 0}},
    "objects": [
      {"type": "sdf", "material": "m", "shape": {"type": "torus", "major": 1.0, "minor": 0.015, "transform": {"rotate": [80, 0, 0]}}},
      {"type": "sdf", "material": "m", "shape": {"type": "box", "size": [2, 0.01, 0.8], "transform": {"translate": [0, -0.4, 0], "rotate": [0, 0, 3]}}},
      {"type": "sdf", "material": "m", "shape": {"type": "capsule", "a": [-1.5, 1, -1], "b": [1.5, 1.1, -1], "radius": 0.008}}],
    "quality": {"sdf_relaxation": OMEGA, "sdf_max_steps": 512}
  })";
  auto render = [&](const std::string& omega) {
    std::string text = scene;
    text.replace(text.find("OMEGA"), 5, omega);
    return renderScene(parseScene(text, "<test>"));
  };
  RenderedImage plain = render("1.0"), relaxed = render("1.8");
  size_t lit = 0, differ = 0;
  for (size_t i = 0; i < plain.rgb.size(); i += 3) {
    lit += plain.rgb[i] > 0.5f;
    differ += (plain.rgb[i] > 0.5f) != (relaxed.rgb[i] > 0.5f);
  }
  EXPECT_GT(lit, 60u) << "the thin features must be visible at all";
  size_t missed = 0;
  for (size_t i = 0; i < plain.rgb.size(); i += 3) missed += plain.rgb[i] > 0.5f && relaxed.rgb[i] <= 0.5f;
  EXPECT_EQ(differ, 0u) << "pixels where over-relaxation missed (" << missed << ") or invented geometry, of " << lit;
}

}  // namespace
}  // namespace vkm::test
