// The full illumination model, term by term against closed form: spot lights, W(theta) (Schlick,
// dielectric and conductor Fresnel), Blinn-Phong, mirror reflection, refraction through a slab,
// total internal reflection, Beer-Lambert absorption, shadows filtered by transparent occluders.
#include <cmath>
#include <complex>

#include "scene/scene_loader.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

class FullModelTest : public ValidationGuard {};

std::string vec(glm::dvec3 v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", v.x, v.y, v.z);
  return buf;
}

// Where the camera ray through pixel (x, y) meets the plane y = 0.
glm::dvec3 planePoint(const SceneDesc& scene, uint32_t x, uint32_t y) {
  Ray3 r = cameraRay(scene, x, y);
  return r.origin + (-r.origin.y / r.direction.y) * r.direction;
}

TEST_F(FullModelTest, SpotLightInsideAtTheEdgeAndOutsideTheCone) {
  const double h = 2.0, angle = 30.0, a = 4.0, kd = 0.8, ka = 0.2, ia = 0.5;
  SceneDesc scene = parseScene(R"({
    "image": {"width": 61, "height": 61},
    "camera": {"position": [0, 4, 0.0001], "look_at": [0, 0, 0], "fov": 60},
    "ambient": 0.5,
    "materials": {"m": {"color": 1, "ka": 0.2, "kd": 0.8, "ks": 0}},
    "objects": [{"type": "plane", "material": "m"}],
    "lights": [{"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0], "angle": 30, "exponent": 4,
                "intensity": 1.5, "attenuation": [1, 0, 0]}]
  })", "<test>");
  RenderedImage image = renderScene(scene);
  int inside = 0, outside = 0;
  for (uint32_t y = 0; y < 61; y += 3)
    for (uint32_t x = 0; x < 61; x += 3) {
      glm::dvec3 p = planePoint(scene, x, y);
      double phi = std::atan2(std::hypot(p.x, p.z), h);
      double margin = std::abs(phi - glm::radians(angle));
      if (margin < 2e-3) continue;  // at the edge itself the cone is inclusive; either side is right
      double want = ka * ia;
      if (phi < glm::radians(angle)) {
        // N.L = cos(phi); attenuation [1, 0, 0] is distance-free; f_ang = cos^a(phi).
        want += kd * 1.5 * std::pow(std::cos(phi), a) * std::cos(phi);
        ++inside;
      } else {
        ++outside;
      }
      EXPECT_NEAR(pixel(image, x, y).x, want, 2e-5) << x << "," << y << " phi " << phi;
    }
  EXPECT_GT(inside, 20);
  EXPECT_GT(outside, 20);
}

// Independent references for W(theta) (std::complex for the conductor).
double schlick(double f0, double c) { return f0 + (1 - f0) * std::pow(1 - c, 5); }
double fresnelDielectric(double c, double eta) {
  double s2 = 1 - c * c, ct = std::sqrt(1 - s2 / (eta * eta));
  double rs = (c - eta * ct) / (c + eta * ct), rp = (eta * c - ct) / (eta * c + ct);
  return 0.5 * (rs * rs + rp * rp);
}
double fresnelConductor(double c, double n, double k) {
  std::complex<double> eta(n, k), s2(1 - c * c, 0);
  std::complex<double> ct = std::sqrt(1.0 - s2 / (eta * eta));
  std::complex<double> rs = (c - eta * ct) / (c + eta * ct), rp = (eta * c - ct) / (eta * c + ct);
  return 0.5 * (std::norm(rs) + std::norm(rp));
}

// W(theta) seen directly: k_d = k_a = 0, k_s = 1, n = 0 (lobe^0 = 1), a directional light at
// incidence theta onto a plane; the centre pixel shows I * W(theta).
TEST_F(FullModelTest, WThetaMatchesFresnelFormulas) {
  struct Mode {
    std::string json;
    std::function<double(double)> w;
  };
  const std::vector<Mode> modes = {
      {R"("fresnel": "schlick", "f0": 0.04)", [](double c) { return schlick(0.04, c); }},
      {R"("fresnel": "dielectric", "ior": 1.5)", [](double c) { return fresnelDielectric(c, 1.5); }},
      {R"("fresnel": "conductor", "conductor_n": 0.27, "conductor_k": 2.78)",
       [](double c) { return fresnelConductor(c, 0.27, 2.78); }},
      {R"("fresnel": "none")", [](double) { return 1.0; }},
  };
  for (const Mode& mode : modes)
    for (double degrees : {0.0, 45.0, 80.0, 89.9}) {
      double theta = glm::radians(degrees);
      glm::dvec3 dir(std::sin(theta), -std::cos(theta), 0);  // travels towards +x: mirror towards the camera
      SceneDesc scene = parseScene(R"({
        "image": {"width": 9, "height": 9},
        "camera": {"position": [4, 3, 0.001], "look_at": [0, 0, 0], "fov": 10},
        "materials": {"m": {"color": 1, "ka": 0, "kd": 0, "ks": 1, "shininess": 0, )" + mode.json + R"(}},
        "objects": [{"type": "plane", "material": "m"}],
        "lights": [{"type": "directional", "direction": )" + vec(dir) + R"(, "intensity": 2}]
      })", "<test>");
      for (Precision p : {Precision::Float, Precision::Double}) {
        RenderedImage image = renderScene(scene, p);
        double want = 2.0 * mode.w(std::cos(theta));
        EXPECT_NEAR(pixel(image, 4, 4).x, want, 1e-5 * std::max(1.0, want)) << mode.json << " at " << degrees;
      }
    }
}

TEST_F(FullModelTest, BlinnLobeIsNDotH) {
  glm::dvec3 dir = glm::normalize(glm::dvec3(0.3, -1, 0.2));
  SceneDesc scene = parseScene(R"({
    "image": {"width": 9, "height": 9},
    "camera": {"position": [2, 3, 1], "look_at": [0, 0, 0], "fov": 10},
    "materials": {"m": {"color": 1, "ka": 0, "kd": 0, "ks": 0.7, "shininess": 12, "specular_model": "blinn"}},
    "objects": [{"type": "plane", "material": "m"}],
    "lights": [{"type": "directional", "direction": )" + vec(dir) + R"(}]
  })", "<test>");
  RenderedImage image = renderScene(scene);
  Ray3 ray = cameraRay(scene, 4, 4);
  glm::dvec3 v = -ray.direction, l = -dir, h = glm::normalize(l + v);
  EXPECT_NEAR(pixel(image, 4, 4).x, 0.7 * std::pow(h.y, 12), 1e-5);
}

TEST_F(FullModelTest, MirrorReflectsTheBackgroundByKr) {
  std::string json = R"({
    "image": {"width": 16, "height": 16},
    "camera": {"position": [0, 2, 3], "look_at": [0, 0, 0], "fov": 30},
    "background": [0.2, 0.4, 0.6], "ambient": 0,
    "materials": {"mirror": {"color": 1, "ka": 0, "kd": 0, "ks": 0, "kr": 0.5}},
    "objects": [{"type": "plane", "material": "mirror"}],
    "quality": {"max_depth": DEPTH}
  })";
  for (int depth : {0, 1}) {
    std::string text = json;
    text.replace(text.find("DEPTH"), 5, std::to_string(depth));
    RenderedImage image = renderScene(parseScene(text, "<test>"));
    glm::dvec3 want = depth ? 0.5 * glm::dvec3(0.2, 0.4, 0.6) : glm::dvec3(0);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(pixel(image, 8, 8)[k], want[k], 1e-6) << "depth " << depth;
  }
}

// A glass slab (k_t = 1, no Fresnel, n = 1.5) in front of a wall whose lit part ends at x = x0:
// the edge seen through the slab moves by the slab's lateral displacement. Every pixel of the
// centre row is checked against rays refracted here in closed form.
TEST_F(FullModelTest, RefractionThroughASlabShiftsTheEdge) {
  const double n = 1.5, d = 2.0, x0 = 3.0, zFront = -1.0, zWall = -5.0;
  const glm::dvec3 sigma(0.5, 0.2, 0.0);
  SceneDesc scene = parseScene(R"({
    "image": {"width": 200, "height": 9},
    "camera": {"position": [0, 0, 0], "look_at": [0, 0, -1], "fov": 8},
    "background": 0, "ambient": 1,
    "materials": {"glass": {"color": 1, "ka": 0, "kd": 0, "ks": 0, "kt": 1, "ior": 1.5, "absorption": [0.5, 0.2, 0]},
                  "wall": {"color": 1, "ka": 1, "kd": 0}},
    "objects": [{"type": "box", "center": [0, 0, -2], "size": [100, 100, 2], "material": "glass"},
                {"type": "box", "center": [-47, 0, -5.05], "size": [100, 100, 0.1], "material": "wall"}]
  })", "<test>");
  RenderedImage image = renderScene(scene);
  auto seesWall = [&](double px, bool slab, double* pathInGlass) {
    Ray3 r = cameraRay(scene, px, 4);
    glm::dvec3 dir = r.direction, p = r.origin;
    *pathInGlass = 0;
    if (slab) {
      p += ((zFront - p.z) / dir.z) * dir;
      double sinI = std::hypot(dir.x, dir.y), sinT = sinI / n, cosT = std::sqrt(1 - sinT * sinT);
      glm::dvec3 lateral = sinI > 0 ? glm::dvec3(dir.x, dir.y, 0) / sinI : glm::dvec3(0);
      glm::dvec3 inside = sinT * lateral + glm::dvec3(0, 0, -cosT);
      *pathInGlass = d / cosT;
      p += *pathInGlass * inside;  // the exit ray is parallel to the entry ray
    }
    p += ((zWall - p.z) / dir.z) * dir;
    return p.x < x0;
  };
  int checked = 0, shiftedPixels = 0;
  for (uint32_t x = 1; x + 1 < 200; ++x) {
    double path, unused;
    bool left = seesWall(x - 1.0, true, &unused), right = seesWall(x + 1.0, true, &unused);
    bool here = seesWall(x, true, &path);
    if (here != left || here != right) continue;  // next to the edge
    if (here != seesWall(x, false, &unused)) ++shiftedPixels;
    glm::dvec3 want = here ? glm::exp(-sigma * path) : glm::dvec3(0);
    glm::dvec3 got = pixel(image, x, 4);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 2e-5) << "column " << x;
    ++checked;
  }
  EXPECT_GT(checked, 190);
  EXPECT_GE(shiftedPixels, 3) << "the slab must visibly shift the edge";
}

// Inside a glass plate (n = 1.5) looking up: rays steeper than the critical angle leave through
// the top face and see the background; the others are totally internally reflected between the
// faces until max_depth and bring back nothing.
TEST_F(FullModelTest, TotalInternalReflection) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 41, "height": 41},
    "camera": {"position": [0, 0, 0], "look_at": [0, 1, 0], "up": [0, 0, 1], "fov": 100},
    "background": 1, "ambient": 0,
    "materials": {"glass": {"color": 1, "ka": 0, "kd": 0, "ks": 0, "kt": 1, "ior": 1.5}},
    "objects": [{"type": "box", "center": [0, 0, 0], "size": [2000, 2, 2000], "material": "glass"}],
    "quality": {"max_depth": 8}
  })", "<test>");
  RenderedImage image = renderScene(scene);
  const double critical = std::asin(1 / 1.5);
  int escaped = 0, trapped = 0;
  for (uint32_t y = 0; y < 41; ++y)
    for (uint32_t x = 0; x < 41; ++x) {
      Ray3 r = cameraRay(scene, x, y);
      double theta = std::acos(r.direction.y);
      if (std::abs(theta - critical) < 0.01) continue;
      double want = theta < critical ? 1.0 : 0.0;
      (theta < critical ? escaped : trapped)++;
      EXPECT_NEAR(pixel(image, x, y).x, want, 1e-5) << x << "," << y << " theta " << theta;
    }
  EXPECT_GT(escaped, 100);
  EXPECT_GT(trapped, 100);
}

// A transparent disk between a slanted distant light and the floor passes k_t of the light.
TEST_F(FullModelTest, ShadowsThroughGlassAreFiltered) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 33, "height": 33},
    "camera": {"position": [0, 6, 0.0001], "look_at": [0, 0, 0], "fov": 30},
    "ambient": 0.5,
    "materials": {"m": {"color": [1, 1, 1], "ka": 0.2, "kd": 0.8, "ks": 0},
                  "glass": {"color": 1, "ka": 0, "kd": 0, "ks": 0, "kt": 0.6}},
    "objects": [{"type": "plane", "material": "m"}, {"type": "disk", "center": [0, 1, 0], "radius": 0.5, "material": "glass"}],
    "lights": [{"type": "directional", "direction": [1, -1, 0], "intensity": 1}],
    "quality": {"max_depth": 2}
  })", "<test>");
  RenderedImage image = renderScene(scene);
  EXPECT_NEAR(pixel(image, 26, 16).x, 0.1 + 0.6 * 0.8 * std::sqrt(0.5), 1e-5);  // in the disk's filtered shadow
  EXPECT_NEAR(pixel(image, 6, 16).x, 0.1 + 0.8 * std::sqrt(0.5), 1e-5);         // in full light
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

// A Warn light's grid converges to the rectangular emitter it samples: with cos^1 falloff and
// inverse-square attenuation, the irradiance under the centre of a 2a x 2b emitter at height h is
// (2 I / A) [a/sqrt(a^2+h^2) atan(b/sqrt(a^2+h^2)) + b/sqrt(b^2+h^2) atan(a/sqrt(b^2+h^2))].
TEST_F(FullModelTest, WarnGridConvergesToTheRectangle) {
  const double a = 0.5, b = 0.75, h = 1.0, intensity = 3.0;
  double sa = std::sqrt(a * a + h * h), sb = std::sqrt(b * b + h * h);
  double want = 2 * intensity / (4 * a * b) * (a / sa * std::atan(b / sa) + b / sb * std::atan(a / sb));
  double previous = 1e9;
  for (int n : {1, 2, 4, 8, 16, 32}) {
    SceneDesc scene = parseScene(R"({
      "image": {"width": 9, "height": 9},
      "camera": {"position": [0, 0.5, 0.0001], "look_at": [0, 0, 0], "fov": 1},
      "ambient": 0,
      "materials": {"m": {"color": 1, "ka": 0, "kd": 1, "ks": 0}},
      "objects": [{"type": "plane", "material": "m"}],
      "lights": [{"type": "warn", "position": [0, 1, 0], "direction": [0, -1, 0], "right": [1, 0, 0],
                  "size": [1.0, 1.5], "exponent": 1, "intensity": 3, "attenuation": [1e-12, 0, 1],
                  "grid": [)" + std::to_string(n) + ", " + std::to_string(n) + R"(], "shadows": false}]
    })", "<test>");
    double got = pixel(renderScene(scene, Precision::Double), 4, 4).x;
    double error = std::abs(got - want) / want;
    EXPECT_LT(error, previous) << n << "x" << n << " grid: the error must shrink";
    previous = error;
  }
  EXPECT_LT(previous, 1e-3) << "32x32 grid";
}

// Flaps: points beyond a flap get exactly nothing from the light; points within get light.
TEST_F(FullModelTest, WarnFlapsCutTheLightExactly) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 41, "height": 41},
    "camera": {"position": [0, 5, 0.0001], "look_at": [0, 0, 0], "fov": 50},
    "ambient": 1,
    "materials": {"m": {"color": 1, "ka": 0.25, "kd": 0.8, "ks": 0}},
    "objects": [{"type": "plane", "material": "m"}],
    "lights": [{"type": "warn", "position": [0, 1.5, 0], "direction": [0, -1, 0], "right": [1, 0, 0],
                "size": [0.5, 0.5], "exponent": 2, "grid": [3, 3], "intensity": 2,
                "flaps": {"x": [-0.75, 1.0], "y": [-0.5, 0.5]}}]
  })", "<test>");
  RenderedImage image = renderScene(scene);
  int cut = 0, lit = 0;
  for (uint32_t y = 0; y < 41; y += 2)
    for (uint32_t x = 0; x < 41; x += 2) {
      glm::dvec3 p = planePoint(scene, x, y);
      // The light's frame: x along "right" (world x), y = direction x right = world -z, origin at the light.
      glm::dvec3 local(p.x, -p.z, 1.5 - p.y);
      bool inside = local.x >= -0.75 && local.x <= 1.0 && local.y >= -0.5 && local.y <= 0.5;
      if (std::abs(local.x + 0.75) < 0.02 || std::abs(local.x - 1.0) < 0.02 || std::abs(std::abs(local.y) - 0.5) < 0.02)
        continue;
      if (inside) {
        EXPECT_GT(pixel(image, x, y).x, 0.25 + 1e-3) << x << "," << y;
        ++lit;
      } else {
        EXPECT_EQ(pixel(image, x, y).x, 0.25f) << x << "," << y << ": beyond a flap, exactly ambient";
        ++cut;
      }
    }
  EXPECT_GT(cut, 50);
  EXPECT_GT(lit, 20);
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

TEST_F(FullModelTest, AmbientOnly) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 8, "height": 8}, "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 20},
    "ambient": [0.5, 0.25, 1.0],
    "materials": {"m": {"color": [0.8, 0.6, 0.4], "ka": 0.3, "kd": 0.9, "ks": 0.5}},
    "objects": [{"type": "sphere", "radius": 1, "material": "m"}]
  })", "<test>");
  glm::dvec3 got = pixel(renderScene(scene), 4, 4);
  EXPECT_NEAR(got.x, 0.8 * 0.3 * 0.5, 1e-7);
  EXPECT_NEAR(got.y, 0.6 * 0.3 * 0.25, 1e-7);
  EXPECT_NEAR(got.z, 0.4 * 0.3 * 1.0, 1e-7);
}

// Phong's peak and falloff: k_s (R.V)^n at pixels around the mirror direction, for several n.
TEST_F(FullModelTest, SpecularPeakAndFalloffFollowCosN) {
  glm::dvec3 dir = glm::normalize(glm::dvec3(-1, -1, 0));  // the mirror direction points at the camera
  for (double n : {1.0, 10.0, 100.0, 1000.0}) {
    SceneDesc scene = parseScene(R"({
      "image": {"width": 41, "height": 41},
      "camera": {"position": [-3, 3, 0], "look_at": [0, 0, 0], "fov": 12},
      "ambient": 0,
      "materials": {"m": {"color": 1, "ka": 0, "kd": 0, "ks": 0.8, "shininess": )" + std::to_string(n) + R"(}},
      "objects": [{"type": "plane", "material": "m"}],
      "lights": [{"type": "directional", "direction": )" + vec(dir) + R"(, "intensity": 1.5}]
    })", "<test>");
    RenderedImage image = renderScene(scene);
    for (uint32_t y = 0; y < 41; y += 4)
      for (uint32_t x = 0; x < 41; x += 4) {
        Ray3 ray = cameraRay(scene, x, y);
        glm::dvec3 l = -dir, r = 2 * l.y * glm::dvec3(0, 1, 0) - l;
        double rv = std::max(0.0, glm::dot(r, -ray.direction));
        double want = 1.5 * 0.8 * std::pow(rv, n);
        EXPECT_NEAR(pixel(image, x, y).x, want, 3e-5 * std::max(1.0, n / 10)) << "n " << n << " at " << x << "," << y;
      }
    EXPECT_NEAR(pixel(image, 20, 20).x, 1.5 * 0.8, 1e-3 * std::max(1.0, n / 100)) << "the peak, n " << n;
  }
}

// Texture lookups at known coordinates: a checkered floor (u = x, v = z) and a striped sphere.
TEST_F(FullModelTest, TextureLookupsAtKnownUVs) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 64, "height": 64},
    "camera": {"position": [0, 8, 0.0001], "look_at": [0, 0, 0], "fov": 60},
    "ambient": 1,
    "materials": {"m": {"color": [1, 1, 1], "ka": 1, "kd": 0,
                        "texture": {"type": "checker", "color": [0, 0, 0], "scale": 0.5, "offset": [0.25, 0]}}},
    "objects": [{"type": "plane", "material": "m"}]
  })", "<test>");
  RenderedImage image = renderScene(scene);
  int checked = 0;
  for (uint32_t y = 1; y < 64; y += 3)
    for (uint32_t x = 1; x < 64; x += 3) {
      glm::dvec3 p = planePoint(scene, x, y);
      double u = p.x * 0.5 + 0.25, v = p.z * 0.5;
      // Near a cell edge: the checker is box-filtered over the pixel's footprint (0.072 uv units
      // here), so pixels whose footprint crosses an edge blend the two cells.
      if (std::abs(u - std::round(u)) < 0.06 || std::abs(v - std::round(v)) < 0.06) continue;
      bool dark = (int(std::floor(u)) + int(std::floor(v))) & 1;
      EXPECT_EQ(pixel(image, x, y).x, dark ? 0.0 : 1.0) << x << "," << y << " uv " << u << "," << v;
      ++checked;
    }
  EXPECT_GT(checked, 300);

  // Sphere: u = longitude / 2pi + 1/2 from atan2(z, x); stripes of 4 cells around.
  SceneDesc sphere = parseScene(R"({
    "image": {"width": 64, "height": 64},
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 30},
    "ambient": 1,
    "materials": {"m": {"color": 1, "ka": 1, "kd": 0, "texture": {"type": "stripes", "color": 0, "scale": [4, 1]}}},
    "objects": [{"type": "sphere", "radius": 1, "material": "m"}]
  })", "<test>");
  RenderedImage s = renderScene(sphere);
  int onSphere = 0;
  for (uint32_t x = 2; x < 64; x += 2) {
    Ray3 ray = cameraRay(sphere, x, 32);
    double b = glm::dot(ray.origin, ray.direction), c = glm::dot(ray.origin, ray.origin) - 1, disc = b * b - c;
    if (disc < 0.01) continue;
    glm::dvec3 p = ray.origin + (-b - std::sqrt(disc)) * ray.direction;
    double u = (std::atan2(p.z, p.x) / (2 * M_PI) + 0.5) * 4;
    if (std::abs(u * 2 - std::round(u * 2)) < 0.05) continue;  // a stripe edge
    bool dark = u - std::floor(u) >= 0.5;
    EXPECT_EQ(pixel(s, x, 32).x, dark ? 0.0 : 1.0) << "column " << x << " u " << u;
    ++onSphere;
  }
  EXPECT_GT(onSphere, 8);
}

// Ray cones widen in a convex mirror: a fine checker seen in a chrome ball is filtered by the
// footprint the reflected cone has where it lands, not by the camera's. The camera looks at a
// mirror sphere (radius 1, 5 away) and sees, reflected straight back, a checker 20 behind it.
// For the central pixels the paraxial cone has width w = 4 g at the mirror (g the pixel's spread
// angle) and spread g + 2 w / r after it, so 24 further on it is about 1.17 wide: 11.7 checker
// cells of 0.1. A box filter that wide leaves at most 0.5 / 11.7^2 = 0.004 of the cells' contrast
// (the checker is 1/2 + 1/2 s(u) s(v), each filtered wave within 1 / width of 0). The camera's
// cone alone (width 28 g = 0.15, 1.5 cells) leaves up to 0.23.
TEST_F(FullModelTest, RayConesWidenInConvexMirrors) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 33, "height": 33},
    "camera": {"position": [0, 0, 0], "look_at": [0, 0, -1], "fov": 10},
    "ambient": 1,
    "materials": {"mirror": {"color": 0, "ka": 0, "kd": 0, "ks": 0, "kr": 1},
                  "wall": {"color": 1, "ka": 1, "kd": 0, "ks": 0,
                           "texture": {"type": "checker", "color": 0, "scale": 10}}},
    "objects": [{"type": "sphere", "center": [0, 0, -5], "radius": 1, "material": "mirror"},
                {"type": "plane", "point": [0, 0, 20], "normal": [0, 0, -1], "material": "wall"}],
    "quality": {"max_depth": 1}
  })", "<test>");
  for (Precision p : {Precision::Float, Precision::Double}) {
    RenderedImage image = renderScene(scene, p, 1);
    for (uint32_t y = 14; y <= 18; ++y)
      for (uint32_t x = 14; x <= 18; ++x)
        EXPECT_NEAR(pixel(image, x, y).x, 0.5, 0.01) << x << "," << y << (p == Precision::Double ? " double" : " float");
  }
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

// A transparency texture: a checkered screen (a plane: no thickness, so ior 1) casts a checkered
// shadow and is seen through per cell. Cells where t = 1 pass
// k_t of the light, cells where t = 0 are opaque.
TEST_F(FullModelTest, TexturedTransparencyFiltersShadowsPerCell) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 65, "height": 65},
    "camera": {"position": [0, 6, 0.0001], "look_at": [0, 0, 0], "fov": 30},
    "ambient": 0.5,
    "materials": {"m": {"color": 1, "ka": 0.2, "kd": 0.8, "ks": 0},
                  "screen": {"color": 1, "ka": 0, "kd": 0, "ks": 0, "kt": 0.5, "ior": 1,
                             "texture": {"type": "checker", "target": "transparency", "scale": 4}}},
    "objects": [{"type": "plane", "material": "m"},
                {"type": "plane", "point": [0, 1, 0], "normal": [0, 1, 0], "material": "screen"}],
    "lights": [{"type": "directional", "direction": [0, -1, 0], "intensity": 1}],
    "quality": {"max_depth": 1}
  })", "<test>");
  RenderedImage image = renderScene(scene);
  int open = 0, closed = 0;
  for (uint32_t y = 1; y < 65; ++y)
    for (uint32_t x = 1; x < 65; ++x) {
      // The camera sees the floor through the screen (weight k_t t); the floor's shadow test
      // crosses the screen straight above the same point (u = x, v = z of the screen plane).
      glm::dvec3 p = planePoint(scene, x, y);
      Ray3 ray = cameraRay(scene, x, y);
      glm::dvec3 q = ray.origin + ((1 - ray.origin.y) / ray.direction.y) * ray.direction;  // on the screen
      double u = 4 * q.x, v = 4 * q.z, us = 4 * p.x, vs = 4 * p.z;
      // The screen seen from the camera is box-filtered over the pixel's footprint (0.165 uv units).
      auto nearEdge = [](double a) { return std::abs(a - std::round(a)) < 0.1; };
      if (nearEdge(u) || nearEdge(v) || nearEdge(us) || nearEdge(vs)) continue;
      double tView = (int(std::floor(u)) + int(std::floor(v))) & 1;
      double tShadow = (int(std::floor(us)) + int(std::floor(vs))) & 1;
      double floor = 0.2 * 0.5 + 0.8 * 0.5 * tShadow;  // ambient + diffuse through k_t t
      double want = 0.5 * tView * floor;
      EXPECT_NEAR(pixel(image, x, y).x, want, 1e-5) << x << "," << y;
      (tView ? open : closed)++;
    }
  EXPECT_GE(open, 40);
  EXPECT_GE(closed, 40);
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

// A stratified subset of a Warn grid is an unbiased estimate: many samples of 4 of 64 points give
// the all-points answer, and fewer shadow rays are traced per sample.
TEST_F(FullModelTest, WarnStratifiedSubsetConvergesToTheFullGrid) {
  auto render = [](uint32_t samples, uint32_t spp, FrameStats* stats) {
    SceneDesc scene = parseScene(R"({
      "image": {"width": 24, "height": 24},
      "camera": {"position": [0, 4, 0.0001], "look_at": [0, 0, 0], "fov": 50},
      "ambient": 0,
      "materials": {"m": {"color": 1, "ka": 0, "kd": 1, "ks": 0}},
      "objects": [{"type": "plane", "material": "m"}, {"type": "sphere", "center": [0, 0.6, 0], "radius": 0.4, "material": "m"}],
      "lights": [{"type": "warn", "position": [0, 2, 0], "direction": [0, -1, 0], "size": [1.5, 1.5], "grid": [8, 8],
                  "samples": )" + std::to_string(samples) + R"(, "intensity": 2}]
    })", "<test>");
    return renderScene(scene, Precision::Float, spp, stats);
  };
  FrameStats full, subset;
  // The same 256 stratified camera samples in both, so only the light sampling differs.
  RenderedImage reference = render(0, 256, &full);
  RenderedImage estimate = render(4, 256, &subset);
  double worst = 0, mean = 0, meanError = 0, bias = 0, n = double(reference.rgb.size() / 3);
  for (size_t i = 0; i < reference.rgb.size(); i += 3) {
    double e = double(estimate.rgb[i]) - double(reference.rgb[i]);
    worst = std::max(worst, std::abs(e));
    meanError += std::abs(e) / n;
    bias += e / n;
    mean += double(reference.rgb[i]) / n;
  }
  // Noise, not bias: small on average, unbiased over the image, bounded at the worst penumbra pixel.
  EXPECT_LT(meanError, 0.01 * mean) << "256 samples of 4 points against all 64 points";
  EXPECT_LT(std::abs(bias), 0.002 * mean);
  EXPECT_LT(worst, 0.1 * mean);
  // Shadow rays per camera sample: at most 4 with the subset, up to 64 with the full grid.
  EXPECT_LE(subset.secondaryRays, 4u * subset.primaryRays);
  EXPECT_GT(full.secondaryRays, 16u * full.primaryRays);
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

// Nested media: a glass slab (n = 1.5) inside a water slab (n = 1.333). Each boundary refracts by
// the ratio of the indices on its two sides (1 -> 1.333 -> 1.5 -> 1.333 -> 1), so the ray leaves
// parallel to how it came, displaced by the water and glass layers together.
TEST_F(FullModelTest, NestedMediaRefractByTheRatioOfIndices) {
  const double x0 = 5.0, zWall = -8.0;
  SceneDesc scene = parseScene(R"({
    "image": {"width": 200, "height": 9},
    "camera": {"position": [0, 0, 0], "look_at": [0, 0, -1], "fov": 8},
    "background": 0, "ambient": 1,
    "materials": {"glass": {"color": 1, "ka": 0, "kd": 0, "ks": 0, "kt": 1, "ior": 1.5},
                  "water": {"color": 1, "ka": 0, "kd": 0, "ks": 0, "kt": 1, "ior": 1.333},
                  "wall": {"color": 1, "ka": 1, "kd": 0}},
    "objects": [{"type": "box", "center": [0, 0, -3], "size": [100, 100, 4], "material": "water"},
                {"type": "box", "center": [0, 0, -3], "size": [99, 99, 3], "material": "glass"},
                {"type": "box", "center": [-45, 0, -8.05], "size": [100, 100, 0.1], "material": "wall"}],
    "quality": {"max_depth": 6}
  })", "<test>");
  RenderedImage image = renderScene(scene);
  // Layers along -z: water [-1, -1.5], glass [-1.5, -4.5], water [-4.5, -5].
  auto seesWall = [&](double px) {
    Ray3 r = cameraRay(scene, px, 4);
    glm::dvec3 p = r.origin + ((-1.0 - r.origin.z) / r.direction.z) * r.direction;
    double sinI = std::hypot(r.direction.x, r.direction.y);
    glm::dvec3 lateral = sinI > 0 ? glm::dvec3(r.direction.x, r.direction.y, 0) / sinI : glm::dvec3(0);
    for (auto [n, thickness] : {std::pair{1.333, 0.5}, {1.5, 3.0}, {1.333, 0.5}}) {  // n sin(theta) is invariant
      double sinT = sinI / n, cosT = std::sqrt(1 - sinT * sinT);
      p += (thickness / cosT) * (sinT * lateral + glm::dvec3(0, 0, -cosT));
    }
    p += ((zWall - p.z) / r.direction.z) * r.direction;
    return p.x < x0;
  };
  int checked = 0;
  for (uint32_t x = 1; x + 1 < 200; ++x) {
    bool here = seesWall(x);
    if (here != seesWall(x - 1.0) || here != seesWall(x + 1.0)) continue;
    EXPECT_NEAR(pixel(image, x, 4).x, here ? 1.0 : 0.0, 1e-5) << "column " << x;
    ++checked;
  }
  EXPECT_GT(checked, 190);
}

}  // namespace
}  // namespace vkm::test
