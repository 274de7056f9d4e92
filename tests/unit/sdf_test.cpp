// Signed-distance objects, on the device through the scene's generated code: distances against
// the formulas (exact primitives to 1e-5), the Lipschitz bound for every node and operation, the
// ellipsoid never overestimating, the cone and hexagonal prism against plain geometry, a traced SDF
// sphere against the analytic one, and a graceful step limit.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "core/error.h"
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

// The generated GLSL against evaluateSdf (the same formulas on the CPU, in double) at random
// points, in both precisions.
void expectMatchesCpu(const std::vector<std::pair<std::string, std::string>>& shapes, uint32_t seed,
                      double floatTolerance, double doubleTolerance) {
  for (const auto& [name, shape] : shapes) {
    SceneDesc scene = sdfScene(shape);
    std::vector<glm::dvec3> points = randomPoints(seed, 500, 2.0);
    for (Precision p : {Precision::Float, Precision::Double}) {
      std::vector<double> got = probeSdf(scene, 0, points, p);
      double tolerance = p == Precision::Double ? doubleTolerance : floatTolerance;
      for (size_t i = 0; i < points.size(); ++i)
        ASSERT_NEAR(got[i], evaluateSdf(scene.sdfObjects[0].root, points[i]), tolerance) << name << " point " << i;
    }
  }
}

TEST_F(SdfTest, DistancesMatchTheFormulas) {
  expectMatchesCpu(exactShapes(), 7, 1e-5, 1e-12);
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
    for (glm::dvec3& p : b) p += glm::dvec3{u(rng), u(rng), u(rng)};
    std::vector<double> fa = probeSdf(scene, 0, a, Precision::Double), fb = probeSdf(scene, 0, b, Precision::Double);
    for (size_t i = 0; i < a.size(); ++i)
      ASSERT_LE(std::abs(fa[i] - fb[i]), glm::length(a[i] - b[i]) * (1 + 1e-9) + 1e-12) << shape << " pair " << i;
  }
}

// The cone and the hexagonal prism against plain geometry, not their shader formulas: the exact
// distance to the solid's surface (the nearest point of its boundary), negative inside. The cone
// (base radius r at y = -h/2, apex at y = h/2) is a triangle turned about the y axis, so in the
// (radial, y) half-plane its distance is the distance to the base and slant segments; the prism's
// hexagon (apothem r, flat sides facing +-z) extruded over |y| <= h/2 is convex.
TEST_F(SdfTest, ConeAndHexPrismMatchGeometricDistances) {
  auto segment = [](glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    glm::dvec2 ab = b - a;
    double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    return glm::length(p - (a + t * ab));
  };
  const double r = 0.6, h = 1.2;
  auto cone = [&](glm::dvec3 p) {
    glm::dvec2 q(std::hypot(p.x, p.z), p.y);
    double d = std::min(segment(q, {0, -h / 2}, {r, -h / 2}), segment(q, {r, -h / 2}, {0, h / 2}));
    bool inside = q.y >= -h / 2 && q.y <= h / 2 && q.x <= r * (h / 2 - q.y) / h;
    return inside ? -d : d;
  };
  const double apothem = 0.5, height = 1.0, circumradius = apothem / std::cos(glm::radians(30.0));
  auto prism = [&](glm::dvec3 p) {
    glm::dvec2 q(p.x, p.z);
    double edge = 1e30;
    bool inHexagon = true;
    for (int k = 0; k < 6; ++k) {
      double a0 = glm::radians(60.0 * k), a1 = glm::radians(60.0 * (k + 1)), am = 0.5 * (a0 + a1);
      glm::dvec2 v0 = circumradius * glm::dvec2(std::cos(a0), std::sin(a0)), v1 = circumradius * glm::dvec2(std::cos(a1), std::sin(a1));
      edge = std::min(edge, segment(q, v0, v1));
      inHexagon = inHexagon && glm::dot(q, glm::dvec2(std::cos(am), std::sin(am))) <= apothem;
    }
    double dy = std::abs(p.y) - height / 2;
    if (inHexagon && dy <= 0) return -std::min(edge, -dy);
    double dxz = inHexagon ? 0.0 : edge;
    return std::hypot(dxz, std::max(dy, 0.0));
  };
  struct Shape {
    std::string json;
    std::function<double(glm::dvec3)> distance;
  };
  const Shape shapes[] = {{R"({"type": "cone", "radius": 0.6, "height": 1.2})", cone},
                          {R"({"type": "hex_prism", "radius": 0.5, "height": 1.0})", prism}};
  for (const Shape& shape : shapes) {
    SceneDesc scene = sdfScene(shape.json);
    std::vector<glm::dvec3> points = randomPoints(17, 500, 1.5);
    std::vector<double> got = probeSdf(scene, 0, points, Precision::Double);
    for (size_t i = 0; i < points.size(); ++i)
      ASSERT_NEAR(got[i], shape.distance(points[i]), 1e-9) << shape.json << " point " << i;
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
    glm::dvec3 o = 5.0 * glm::normalize(glm::dvec3{u(rng), u(rng), u(rng)});
    rays.push_back({o, glm::normalize(1.3 * glm::dvec3{u(rng), u(rng), u(rng)} - o)});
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
  RenderedImage image = renderScene(scene, Precision::Float, 1, &stats, true);
  // The limit is hit (the case under test happens), no sample is non-finite (the shader's count,
  // before it writes such a sample as 0), and a march at its limit is a miss: where it ends, the
  // scene looks as it does without its SDF objects (the ground, the sky, unshadowed), not a hole.
  EXPECT_GT(stats.sdf.stepLimitHits, uint64_t(image.width) * image.height / 4);
  EXPECT_EQ(stats.nonFiniteSamples, 0u);
  SceneDesc without = scene;
  without.sdfObjects.clear();
  RenderedImage plain = renderScene(without, Precision::Float, 1);
  size_t same = 0, pixels = size_t(image.width) * image.height;
  for (size_t p = 0; p < pixels; ++p) {
    bool equal = true;
    for (int c = 0; c < 3; ++c) equal = equal && std::abs(image.rgb[3 * p + c] - plain.rgb[3 * p + c]) < 1e-4f;
    same += equal;
  }
  EXPECT_GT(same, pixels / 2);
}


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


// Deformations, displacement and repetition: the generated GLSL computes what the CPU twin does.
const std::vector<std::pair<std::string, std::string>>& deformedShapes() {
  static const std::vector<std::pair<std::string, std::string>> shapes = {
      {"twist", R"({"type": "twist", "rate": 1.3, "child": {"type": "box", "size": [0.6, 1.6, 0.4]}})"},
      {"bend", R"({"type": "bend", "rate": 0.8, "child": {"type": "box", "size": [1.6, 0.3, 0.4]}, "transform": {"translate": [0.1, 0.2, 0]}})"},
      {"displace", R"({"type": "displace", "amplitude": 0.1, "frequency": 3, "octaves": 3, "child": {"type": "sphere", "radius": 0.8}})"},
      {"repeat", R"({"type": "repeat", "period": [0.9, 0, 1.1], "child": {"type": "sphere", "radius": 0.3}})"},
      {"repeat_finite", R"({"type": "repeat", "period": 0.7, "count": [3, 2, 1], "child": {"type": "sphere", "radius": 0.2}})"},
  };
  return shapes;
}

TEST_F(SdfTest, DeformedNodesMatchTheirCpuTwin) { expectMatchesCpu(deformedShapes(), 17, 2e-5, 1e-10); }

// Repetition of a sphere is exact: the distance to the nearest copy of the lattice (clamped to
// the copies that exist when finite).
TEST_F(SdfTest, RepetitionIsTheDistanceToTheNearestCopy) {
  SceneDesc infinite = sdfScene(R"({"type": "repeat", "period": [1.5, 0, 2], "child": {"type": "sphere", "radius": 0.4}})");
  SceneDesc finite = sdfScene(R"({"type": "repeat", "period": 1, "count": [4, 1, 3], "child": {"type": "sphere", "radius": 0.3}})");
  std::vector<glm::dvec3> points = randomPoints(29, 400, 6.0);
  std::vector<double> gotInfinite = probeSdf(infinite, 0, points, Precision::Double);
  std::vector<double> gotFinite = probeSdf(finite, 0, points, Precision::Double);
  for (size_t i = 0; i < points.size(); ++i) {
    glm::dvec3 p = points[i];
    double nearest = 1e30;
    for (int a = -6; a <= 6; ++a)
      for (int c = -6; c <= 6; ++c) nearest = std::min(nearest, glm::length(p - glm::dvec3(1.5 * a, 0, 2 * c)) - 0.4);
    EXPECT_NEAR(gotInfinite[i], nearest, 1e-12) << i;
    nearest = 1e30;
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c < 3; ++c) nearest = std::min(nearest, glm::length(p - glm::dvec3(a - 1.5, 0, c - 1.0)) - 0.3);
    EXPECT_NEAR(gotFinite[i], nearest, 1e-12) << i;
  }
}

// Twist, bend and displacement overestimate distances; each node's derived step scale restores
// |f(a) - f(b)| <= L |a - b| with L = 1 / step scale, on pairs inside the object's bound.
TEST_F(SdfTest, DeformedNodesKeepTheirDeclaredLipschitzBound) {
  for (const auto& [name, shape] : deformedShapes()) {
    SceneDesc scene = sdfScene(shape);
    const SdfObjectDesc& object = scene.sdfObjects[0];
    double lipschitz = 1 / object.stepScale;
    if (name == "twist" || name == "bend" || name == "displace") {
      EXPECT_GT(lipschitz, 1.2) << name;
    }
    BoundingSphere bound = sdfBound(object.root);
    double extent = bound.radius > 0 ? bound.radius : 3.0;
    std::vector<glm::dvec3> a = randomPoints(31, 2000, extent * 0.577), b = a;
    std::mt19937 rng(37);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (size_t i = 0; i < a.size(); ++i) {
      a[i] += bound.radius > 0 ? bound.center : glm::dvec3(0);
      b[i] = a[i] + glm::dvec3{u(rng), u(rng), u(rng)};
    }
    std::vector<double> fa = probeSdf(scene, 0, a, Precision::Double), fb = probeSdf(scene, 0, b, Precision::Double);
    double worst = 0;
    for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(fa[i] - fb[i]) / glm::length(a[i] - b[i]));
    EXPECT_LE(worst, lipschitz * (1 + 1e-9)) << name;
    // And the bound is not wildly loose: the steepest pair is within a factor of 3 of it.
    EXPECT_GT(worst * 3, lipschitz) << name << ": step scale " << object.stepScale << " wastes steps";
  }
}

TEST(SdfNoise, StaysWithinItsDeclaredBounds) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-40, 40), d(-1, 1);
  double largest = 0, steepest = 0;
  for (int i = 0; i < 200000; ++i) {
    glm::dvec3 p{u(rng), u(rng), u(rng)}, dir = glm::normalize(glm::dvec3{d(rng), d(rng), d(rng)});
    double n = noise3(p);
    largest = std::max(largest, std::abs(n));
    steepest = std::max(steepest, std::abs(noise3(p + 1e-4 * dir) - n) / 1e-4);
  }
  EXPECT_LE(largest, kNoiseMax);
  EXPECT_LE(steepest, kNoiseLipschitz);
  EXPECT_GT(largest, 0.5);  // and it is noise at all
  EXPECT_GT(steepest, 1.5);
}

TEST(SdfParse, TwistInAnUnboundedObjectNeedsAStepScale) {
  try {
    sdfScene(R"({"type": "twist", "rate": 1, "child": {"type": "plane"}})");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/objects/0/shape/step_scale"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(sdfScene(R"({"type": "twist", "rate": 1, "step_scale": 0.5, "child": {"type": "plane"}})"));
  EXPECT_THROW(sdfScene(R"({"type": "repeat", "child": {"type": "sphere"}})"), Error);
  EXPECT_THROW(sdfScene(R"({"type": "repeat", "period": 1, "count": 0, "child": {"type": "sphere"}})"), Error);
  EXPECT_THROW(sdfScene(R"({"type": "displace", "amplitude": 0.1})"), Error);
}

// One ray marches over 100,000 steps: parallel to a plane at height h, toward a wall D away, it
// advances h a step. Mesa 22.3 would end the loop at 65,535 iterations (a miss); Mesa 25 reaches
// the wall at the analytic distance.
TEST_F(SdfTest, OneRayMarchesMoreThanOneHundredThousandSteps) {
  const double h = 1e-4, wall = 12.0;
  SceneDesc scene = sdfScene(R"({"type": "union", "children": [{"type": "plane", "offset": -0.0001},
      {"type": "box", "size": [1, 10, 10], "transform": {"translate": [12.5, 0, 0]}}]})",
                             R"(, "quality": {"sdf_max_steps": 400000, "sdf_threshold": 1e-9, "sdf_relaxation": 1})");
  std::vector<ProbeResult> got = probe(scene, {{glm::dvec3(0, 0, 0), glm::dvec3(1, 0, 0)}}, Precision::Double);
  ASSERT_TRUE(got[0].hit);
  EXPECT_NEAR(got[0].t, wall, 1e-6);
  EXPECT_GT(got[0].steps, 100000u);
  EXPECT_NEAR(double(got[0].steps), wall / h, 0.01 * wall / h);
}

// The frame's step statistics: every pixel's count adds up to the total, the step limit is
// counted, and the step image is what the counts say.
TEST_F(SdfTest, StepStatisticsAddUp) {
  SceneDesc scene = loadScene(sourcePath("../scenes/sdf.json"));
  scene.width = 96;
  scene.height = 54;
  FrameStats stats;
  RenderedImage image = renderScene(scene, Precision::Float, 2, &stats, true);
  ASSERT_EQ(image.sdfSteps.size(), size_t(96) * 54);
  double sum = 0;
  for (float s : image.sdfSteps) sum += double(s);
  EXPECT_NEAR(sum * 2, double(stats.sdf.steps), 1e-6 * double(stats.sdf.steps));  // per sample, 2 samples
  EXPECT_GT(stats.sdf.marches, uint64_t(96 * 54));
  EXPECT_LE(stats.sdf.maxSteps, scene.quality.sdfMaxSteps);
  EXPECT_GT(stats.sdf.meanSteps(), 1.0);
  EXPECT_LT(stats.sdf.meanSteps(), double(scene.quality.sdfMaxSteps));

  scene.quality.sdfMaxSteps = 3;
  FrameStats limited;
  renderScene(scene, Precision::Float, 1, &limited, true);
  EXPECT_GT(limited.sdf.stepLimitHits, uint64_t(96 * 54) / 10);
  EXPECT_EQ(limited.sdf.maxSteps, 3u);
  EXPECT_EQ(limited.nonFiniteSamples, 0u);
}

// Bounding spheres only skip empty space; the normals' two techniques agree.
TEST_F(SdfTest, BoundsAndNormalTechniquesDoNotChangeTheImage) {
  SceneDesc scene = loadScene(sourcePath("../scenes/sdf_showcase.json"));
  scene.width = 128;
  scene.height = 72;
  RenderedImage bounded = renderScene(scene);
  scene.quality.sdfBounds = false;
  RenderedImage unbounded = renderScene(scene);
  scene.quality.sdfBounds = true;
  scene.quality.sdfNormals = SdfNormals::Central;
  RenderedImage central = renderScene(scene);
  size_t differ = 0, differNormals = 0;
  for (size_t i = 0; i < bounded.rgb.size(); ++i) {
    differ += std::abs(bounded.rgb[i] - unbounded.rgb[i]) > 2e-2f;
    differNormals += std::abs(bounded.rgb[i] - central.rgb[i]) > 2e-2f;
  }
  EXPECT_LT(differ, bounded.rgb.size() / 500) << "values that changed without bounds";
  EXPECT_LT(differNormals, bounded.rgb.size() / 500) << "values that changed with central differences";
}


// Soft shadows of an SDF sphere on an analytic floor under a directional light at 45 degrees,
// seen from straight above the shadow: black in the umbra, the unshadowed Lambert value
// (cos 45) far from it, and a monotonic penumbra across the geometric shadow's edge, where hard
// shadows jump.
TEST_F(SdfTest, SoftShadowsHaveAPenumbraAcrossTheShadowEdge) {
  std::string text = R"({
    "image": {"width": 9, "height": 129},
    "camera": {"position": [1.5, 8, 0], "look_at": [1.5, 0, 0], "up": [0, 0, 1], "fov": 14},
    "ambient": 0, "background": 0,
    "materials": {"floor": {"color": 1, "ka": 0, "kd": 1}},
    "objects": [{"type": "plane", "material": "floor"},
                {"type": "sdf", "shape": {"type": "sphere", "radius": 0.5, "transform": {"translate": [0, 1.5, 0]}}}],
    "lights": [{"type": "directional", "direction": [1, -1, 0], "intensity": 1, "penumbra": PENUMBRA}]
  })";
  auto render = [&](const char* penumbra) {
    std::string t = text;
    t.replace(t.find("PENUMBRA"), 8, penumbra);
    SceneDesc scene = parseScene(t, "<test>");
    return std::pair{scene, renderScene(scene)};
  };
  auto [scene, soft] = render("6");
  RenderedImage hard = render("0").second;
  const double lit = std::sqrt(0.5);
  // The image column through the shadow's centre, from the centre (z = 0) outward.
  std::vector<double> softRow, hardRow, z;
  for (uint32_t y = 64; y < 129; ++y) {
    Ray3 ray = cameraRay(scene, 4, y);
    double t = -ray.origin.y / ray.direction.y;
    z.push_back(std::abs(ray.origin.z + t * ray.direction.z));
    softRow.push_back(pixel(soft, 4, y).x);
    hardRow.push_back(pixel(hard, 4, y).x);
  }
  EXPECT_EQ(softRow.front(), 0.0);
  EXPECT_NEAR(softRow.back(), lit, 1e-5);
  size_t inPenumbra = 0;
  for (size_t i = 0; i < z.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(softRow[i], softRow[i - 1] - 1e-6) << "z " << z[i];
    }
    EXPECT_LE(softRow[i], hardRow[i] + 1e-6) << "soft shadows only darken: z " << z[i];
    EXPECT_NEAR(hardRow[i], z[i] < 0.5 - 0.01 ? 0.0 : (z[i] > 0.5 + 0.01 ? lit : hardRow[i]), 1e-5) << "z " << z[i];
    inPenumbra += softRow[i] > 0.05 * lit && softRow[i] < 0.95 * lit;
  }
  EXPECT_GE(inPenumbra, 4u) << "a penumbra several pixels wide";
}

// SDF normals, either technique, against the analytic sphere's at hits.
TEST_F(SdfTest, NormalsOfBothTechniquesMatchTheSphere) {
  for (const char* technique : {"tetrahedron", "central"}) {
    SceneDesc scene = sdfScene(R"({"type": "sphere", "radius": 1})",
                               std::string(R"(, "quality": {"sdf_normals": ")") + technique + "\"}");
    std::mt19937 rng(43);
    std::uniform_real_distribution<double> u(-0.7, 0.7);
    std::vector<Ray3> rays;
    for (int i = 0; i < 200; ++i) rays.push_back({glm::dvec3{u(rng), u(rng), 4.0}, glm::dvec3(0, 0, -1)});
    std::vector<ProbeResult> got = probe(scene, rays, Precision::Double);
    for (size_t i = 0; i < rays.size(); ++i) {
      ASSERT_TRUE(got[i].hit) << technique << " " << i;
      glm::dvec3 exact = glm::normalize(rays[i].origin + got[i].t * rays[i].direction);
      EXPECT_GT(glm::dot(got[i].normal, exact), 1 - 1e-6) << technique << " " << i;
    }
  }
}


// Rounding and shells add world units after a node's scale: a sphere of radius 1 scaled by 0.5
// and rounded by 0.2 reaches 0.7, and its bound must too.
TEST(SdfBound, RoundingAfterScaleStaysInside) {
  SceneDesc scene = sdfScene(R"({"type": "sphere", "radius": 1, "round": 0.2, "onion": 0.05, "transform": {"scale": 0.5}})");
  BoundingSphere b = sdfBound(scene.sdfObjects[0].root);
  EXPECT_NEAR(evaluateSdf(scene.sdfObjects[0].root, {0.75, 0, 0}), 0.0, 1e-12);
  EXPECT_GE(b.radius, 0.75);
  EXPECT_LE(b.radius, 0.75 + 1e-9);
}

}  // namespace
}  // namespace vkm::test
