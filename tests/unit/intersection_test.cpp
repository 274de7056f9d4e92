// Each analytic primitive, traced by the shaders' own code (probe pass), against closed-form
// distances and normals computed here in long double: random rays with fixed seeds, rays from
// inside, tangent rays, rays parallel to faces; float and double builds.
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <optional>
#include <random>

#include "scene/scene_loader.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

using LD = long double;
struct Exact {
  LD t;
  glm::dvec3 normal;
};

// Closed-form closest hit in t > 0 of a primitive in its own placement (object space).
std::optional<Exact> exactLocal(const PrimitiveDesc& p, glm::dvec3 o, glm::dvec3 d) {
  auto better = [](std::optional<Exact>& best, LD t, glm::dvec3 n) {
    if (t > 0 && (!best || t < best->t)) best = Exact{t, n};
  };
  std::optional<Exact> best;
  auto solve = [](LD a, LD b, LD c, LD* r0, LD* r1) {  // a t^2 + b t + c = 0
    LD disc = b * b - 4 * a * c;
    if (disc < 0 || a == 0) return false;
    LD s = std::sqrt(disc);
    *r0 = (-b - s) / (2 * a);
    *r1 = (-b + s) / (2 * a);
    return true;
  };
  switch (p.kind) {
    case PrimitiveKind::Sphere: {
      glm::dvec3 f = o - p.center;
      LD r0, r1;
      if (solve(glm::dot(d, d), 2 * LD(glm::dot(f, d)), LD(glm::dot(f, f)) - LD(p.radius) * p.radius, &r0, &r1)) {
        better(best, r0, (o + double(r0) * d - p.center) / p.radius);
        better(best, r1, (o + double(r1) * d - p.center) / p.radius);
      }
      break;
    }
    case PrimitiveKind::Plane: {
      LD denom = glm::dot(p.normal, d);
      if (denom != 0) better(best, LD(glm::dot(p.normal, p.center - o)) / denom, p.normal);
      break;
    }
    case PrimitiveKind::Box: {
      glm::dvec3 lo = p.center - 0.5 * p.size, hi = p.center + 0.5 * p.size;
      for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
          if (d[axis] == 0) continue;
          LD plane = side ? hi[axis] : lo[axis];
          LD t = (plane - o[axis]) / LD(d[axis]);
          glm::dvec3 q = o + double(t) * d;
          bool inside = true;
          for (int k = 0; k < 3; ++k)
            if (k != axis) inside = inside && q[k] >= lo[k] && q[k] <= hi[k];
          glm::dvec3 n(0);
          n[axis] = side ? 1 : -1;
          if (inside) better(best, t, n);
        }
      break;
    }
    case PrimitiveKind::Disk: {
      LD denom = glm::dot(p.normal, d);
      if (denom == 0) break;
      LD t = LD(glm::dot(p.normal, p.center - o)) / denom;
      glm::dvec3 q = o + double(t) * d - p.center;
      if (glm::dot(q, q) <= p.radius * p.radius) better(best, t, p.normal);
      break;
    }
    case PrimitiveKind::Cylinder:
    case PrimitiveKind::Cone: {
      // Axis frame: y along the axis from the base; radius r0 + k y.
      glm::dvec3 a = p.axis;
      LD r0 = p.radius, r1 = p.kind == PrimitiveKind::Cone ? p.topRadius : p.radius, h = p.height;
      LD k = (r1 - r0) / h;
      glm::dvec3 ob = o - p.center;
      LD oa = glm::dot(ob, a), da = glm::dot(d, a);
      glm::dvec3 op = ob - double(oa) * a, dp = d - double(da) * a;
      LD w = r0 + k * oa, wd = k * da;
      LD A = LD(glm::dot(dp, dp)) - wd * wd, B = 2 * (LD(glm::dot(op, dp)) - w * wd), C = LD(glm::dot(op, op)) - w * w;
      LD t0, t1;
      if (solve(A, B, C, &t0, &t1))
        for (LD t : {t0, t1}) {
          LD y = oa + t * da;
          if (y < 0 || y > h) continue;
          glm::dvec3 radial = op + double(t) * dp;
          better(best, t, glm::normalize(radial / glm::length(radial) - double(k) * a));
        }
      for (int cap = 0; cap < 2; ++cap) {
        LD y = cap ? h : 0, r = cap ? r1 : r0;
        if (da == 0 || r == 0) continue;
        LD t = (y - oa) / da;
        glm::dvec3 q = op + double(t) * dp;
        if (glm::dot(q, q) <= r * r) better(best, t, cap ? a : -a);
      }
      break;
    }
    case PrimitiveKind::Capsule: {
      // The side where 0 <= y <= h, the end spheres beyond.
      glm::dvec3 a = p.axis, ob = o - p.center;
      LD h = p.height, r = p.radius, oa = glm::dot(ob, a), da = glm::dot(d, a);
      glm::dvec3 op = ob - double(oa) * a, dp = d - double(da) * a;
      LD t0, t1;
      if (solve(LD(glm::dot(dp, dp)), 2 * LD(glm::dot(op, dp)), LD(glm::dot(op, op)) - r * r, &t0, &t1))
        for (LD t : {t0, t1}) {
          LD y = oa + t * da;
          if (y >= 0 && y <= h) better(best, t, glm::normalize(op + double(t) * dp));
        }
      for (int end = 0; end < 2; ++end) {
        glm::dvec3 c = p.center + (end ? p.height : 0.0) * a, f = o - c;
        if (!solve(glm::dot(d, d), 2 * LD(glm::dot(f, d)), LD(glm::dot(f, f)) - r * r, &t0, &t1)) continue;
        for (LD t : {t0, t1}) {
          LD y = oa + t * da;
          if (end ? y >= h : y <= 0) better(best, t, (o + double(t) * d - c) / p.radius);
        }
      }
      break;
    }
  }
  return best;
}

// World-space closest hit: the ray goes to object space through the inverse transform (t is kept).
std::optional<Exact> exactWorld(const PrimitiveDesc& p, const Ray3& ray) {
  glm::dmat4 inv = glm::inverse(p.worldFromObject);
  glm::dvec3 o(inv * glm::dvec4(ray.origin, 1.0)), d(inv * glm::dvec4(ray.direction, 0.0));
  auto hit = exactLocal(p, o, d);
  if (hit) hit->normal = glm::normalize(glm::transpose(glm::dmat3(inv)) * hit->normal);
  return hit;
}

SceneDesc sceneWith(const std::string& objectJson) {
  return parseScene(R"({"objects": [)" + objectJson + "]}", "<test>");
}

struct Case {
  std::string name;
  std::string json;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"sphere", R"({"type": "sphere", "center": [0.3, -0.2, 0.1], "radius": 1.3})"},
      {"ellipsoid", R"({"type": "sphere", "radius": 1, "transform": {"scale": [1.5, 0.6, 1.0], "rotate": [20, 40, 0], "translate": [0.2, 0, 0]}})"},
      {"plane", R"({"type": "plane", "point": [0, -0.5, 0], "normal": [0.2, 1, 0.1]})"},
      {"box", R"({"type": "box", "center": [0.1, 0.2, -0.1], "size": [1.6, 1.0, 2.0]})"},
      {"box_rotated", R"({"type": "box", "size": [1.6, 1.0, 2.0], "transform": {"rotate": [30, 45, 10]}})"},
      {"disk", R"({"type": "disk", "center": [0, 0.2, 0], "normal": [0.3, 1, -0.2], "radius": 1.4})"},
      {"cylinder", R"({"type": "cylinder", "base": [0, -1, 0], "axis": [0.2, 1, 0.1], "radius": 0.8, "height": 2})"},
      {"cylinder_sheared", R"({"type": "cylinder", "base": [0, -1, 0], "radius": 0.8, "height": 2, "transform": {"scale": [1, 1, 0.5], "rotate": [0, 0, 30]}})"},
      {"cone", R"({"type": "cone", "base": [0, -1, 0], "axis": [0, 1, 0.3], "radius": 1.0, "height": 2})"},
      {"frustum", R"({"type": "cone", "base": [0, -1, 0], "radius": 1.0, "top_radius": 0.4, "height": 1.8})"},
      {"capsule", R"({"type": "capsule", "base": [0.1, -0.9, 0], "axis": [0.3, 1, -0.2], "radius": 0.6, "height": 1.7})"},
      {"capsule_sheared", R"({"type": "capsule", "base": [0, -0.8, 0], "radius": 0.5, "height": 1.5, "transform": {"scale": [1.4, 1, 0.6], "rotate": [25, 0, 40]}})"},
  };
  return all;
}

// Rays from a sphere of radius 6 aimed into the object's neighbourhood, plus rays from inside.
std::vector<Ray3> randomRays(uint32_t seed, size_t count, bool closed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  auto onSphere = [&] {
    glm::dvec3 v;
    do v = {u(rng), u(rng), u(rng)};
    while (glm::length(v) > 1 || glm::length(v) < 1e-3);
    return glm::normalize(v);
  };
  std::vector<Ray3> rays;
  for (size_t i = 0; i < count; ++i) {
    glm::dvec3 origin = 6.0 * onSphere();
    glm::dvec3 target{1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)};  // braces: drawn left to right on every compiler
    rays.push_back({origin, glm::normalize(target - origin)});
  }
  if (closed)
    for (size_t i = 0; i < count / 4; ++i) {
      glm::dvec3 origin{0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
      rays.push_back({origin, onSphere()});
    }
  return rays;
}

// True when nudging the ray origin changes the exact hit/miss answer: a grazing ray, ill-posed.
bool ambiguous(const PrimitiveDesc& p, const Ray3& ray) {
  bool hit = exactWorld(p, ray).has_value();
  for (int axis = 0; axis < 3; ++axis)
    for (double s : {-1e-4, 1e-4}) {
      Ray3 nudged = ray;
      nudged.origin[axis] += s;
      if (exactWorld(p, nudged).has_value() != hit) return true;
    }
  return false;
}

class IntersectionTest : public ValidationGuard, public ::testing::WithParamInterface<std::tuple<size_t, Precision>> {};

TEST_P(IntersectionTest, MatchesClosedForm) {
  auto [index, precision] = GetParam();
  const Case& c = cases()[index];
  SceneDesc scene = sceneWith(c.json);
  const PrimitiveDesc& prim = scene.primitives[0];
  bool closed = prim.kind != PrimitiveKind::Plane && prim.kind != PrimitiveKind::Disk;
  std::vector<Ray3> rays = randomRays(1234 + static_cast<uint32_t>(index), 400, closed);
  std::vector<ProbeResult> got = probe(scene, rays, precision);
  const double tol = precision == Precision::Double ? 1e-9 : 2e-5;
  int hits = 0, checked = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    auto want = exactWorld(prim, rays[i]);
    if (ambiguous(prim, rays[i])) continue;
    ++checked;
    ASSERT_EQ(got[i].hit, want.has_value()) << c.name << " ray " << i;
    ASSERT_EQ(got[i].anyHit, want.has_value()) << c.name << " ray " << i << " (any-hit)";
    if (!want) continue;
    ++hits;
    double t = double(want->t);
    // t's condition number is 1 / |cos| of the incidence angle (a grazing ray meets the surface far
    // along itself for a small change of direction): the bound grows with it, to 1000x.
    double cosIncidence = std::abs(glm::dot(want->normal, rays[i].direction));
    EXPECT_NEAR(got[i].t, t, tol * std::max(1.0, t) / std::max(cosIncidence, 1e-3)) << c.name << " ray " << i;
    // Normals: the shader faces them outwards, like the closed form.
    EXPECT_GT(glm::dot(got[i].normal, want->normal), 1.0 - 10 * tol) << c.name << " ray " << i;
  }
  EXPECT_GT(hits, 100) << "too few hits to mean anything";
  EXPECT_GT(checked, 380);
}

INSTANTIATE_TEST_SUITE_P(Primitives, IntersectionTest,
                         ::testing::Combine(::testing::Range<size_t>(0, 12),
                                            ::testing::Values(Precision::Float, Precision::Double)),
                         [](const auto& param) {
                           return cases()[std::get<0>(param.param)].name +
                                  (std::get<1>(param.param) == Precision::Double ? "_double" : "_float");
                         });

class EdgeRayTest : public ValidationGuard {};

TEST_F(EdgeRayTest, RayFromInsideSphereHitsFarSide) {
  SceneDesc scene = sceneWith(R"({"type": "sphere", "center": [0, 0, 0], "radius": 2})");
  auto got = probe(scene, {{{0.5, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {0, 0, -1}}}, Precision::Float);
  ASSERT_TRUE(got[0].hit);
  EXPECT_NEAR(got[0].t, 1.5, 1e-6);
  EXPECT_NEAR(got[1].t, 2.0, 1e-6);
  EXPECT_NEAR(got[0].normal.x, 1.0, 1e-6);  // outward normal; shading flips it to face the ray
}

TEST_F(EdgeRayTest, TangentRaysGrazeTheSphereOrMissCleanly) {
  SceneDesc scene = sceneWith(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1})");
  std::vector<Ray3> rays;
  for (int i = 0; i < 64; ++i) {
    double a = i * 0.0981747;  // around the sphere
    glm::dvec3 touch(std::cos(a), std::sin(a), 0);
    glm::dvec3 along(0, 0, 1);
    rays.push_back({touch - 5.0 * along, along});
  }
  auto got = probe(scene, rays, Precision::Float);
  for (size_t i = 0; i < rays.size(); ++i) {
    EXPECT_TRUE(std::isfinite(got[i].t));
    if (got[i].hit) {
      EXPECT_NEAR(got[i].t, 5.0, 5e-3) << i;  // a tangent hit is at the touching point
    }
  }
}

TEST_F(EdgeRayTest, RaysParallelToBoxFaces) {
  SceneDesc scene = sceneWith(R"({"type": "box", "center": [0, 0, 0], "size": 2})");
  auto got = probe(scene,
                   {{{-5, 0.5, 0.5}, {1, 0, 0}},     // inside both other slabs: hits x = -1
                    {{-5, 1.5, 0.0}, {1, 0, 0}},     // outside the y slab: misses
                    {{-5, 1.0, 0.0}, {1, 0, 0}},     // exactly on the y = 1 face plane
                    {{0, 0, 0}, {0, 0, 1}}},         // from inside: the far face
                   Precision::Float);
  ASSERT_TRUE(got[0].hit);
  EXPECT_NEAR(got[0].t, 4.0, 1e-6);
  EXPECT_NEAR(got[0].normal.x, -1.0, 1e-6);
  EXPECT_FALSE(got[1].hit);
  EXPECT_TRUE(std::isfinite(got[2].t));
  ASSERT_TRUE(got[3].hit);
  EXPECT_NEAR(got[3].t, 1.0, 1e-6);
}

TEST_F(EdgeRayTest, RayParallelToPlaneMisses) {
  SceneDesc scene = sceneWith(R"({"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0]})");
  auto got = probe(scene, {{{0, 1, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}, {{0, 1, 0}, {0, -1, 0}}}, Precision::Float);
  EXPECT_FALSE(got[0].hit);
  EXPECT_FALSE(got[1].hit);  // inside the plane: no hit, no NaN
  ASSERT_TRUE(got[2].hit);
  EXPECT_NEAR(got[2].t, 1.0, 1e-7);
}

TEST_F(EdgeRayTest, HugeAndTinyScalesKeepRelativePrecision) {
  for (double scale : {1e-6, 1e6}) {
    SceneDesc scene = sceneWith(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "transform": {"scale": )" +
                                std::to_string(scale) + "}}");
    auto got = probe(scene, {{{0, 0, -10 * scale}, {0, 0, 1}}, {{0.5 * scale, 0, -10 * scale}, {0, 0, 1}}}, Precision::Float);
    ASSERT_TRUE(got[0].hit) << scale;
    EXPECT_NEAR(got[0].t, 9 * scale, 1e-5 * scale);
    EXPECT_NEAR(got[1].t, (10 - std::sqrt(0.75)) * scale, 1e-5 * scale);
  }
}

}  // namespace
}  // namespace vkm::test
