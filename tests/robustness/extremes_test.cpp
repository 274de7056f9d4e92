// Numerical extremes: tiny and huge scene scales, huge Phong exponents, a light touching the
// surface, grazing views. No NaN or Inf, and the answers that closed form or invariance fix.
#include <cmath>

#include "scene/scene_loader.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

class ExtremesTest : public ValidationGuard {};

SceneDesc scaled(SceneDesc scene, double s) {
  scene.camera.position *= s;
  scene.camera.lookAt *= s;
  for (PrimitiveDesc& p : scene.primitives) {
    p.center *= s;
    p.radius *= s;
  }
  for (LightDesc& l : scene.lights) l.position *= s;  // attenuation [1, 0, 0]: radiance is scale-free
  for (MeshInstanceDesc& m : scene.meshInstances) m.worldFromObject = glm::dmat4(glm::dmat3(s)) * m.worldFromObject;
  return scene;
}

// The scene at 1e-6 and 1e6 times its size renders the same image, no value non-finite; only
// silhouette and shadow-edge pixels may flip.
void expectScaleInvariant(const SceneDesc& scene) {
  RenderedImage reference = renderScene(scene);
  for (double s : {1e-6, 1e6}) {
    FrameStats stats;
    RenderedImage image = renderScene(scaled(scene, s), Precision::Float, 0, &stats);
    EXPECT_EQ(stats.nonFiniteSamples, 0u);
    size_t differ = 0;
    for (size_t i = 0; i < image.rgb.size(); ++i)
      if (std::abs(image.rgb[i] - reference.rgb[i]) > 1e-3f) ++differ;
    EXPECT_LT(double(differ) / double(image.rgb.size()), 2e-3) << "scale " << s << ": " << differ << " values differ";
  }
}

// Ray offsets, intersection and shadow tests are all relative to the scene's magnitude.
TEST_F(ExtremesTest, ImageIsInvariantUnderSceneScale) {
  SceneDesc scene = loadScene(sourcePath("../scenes/spheres.json"));
  scene.width = 160;
  scene.height = 90;
  expectScaleInvariant(scene);
}

// The same for a mesh: triangles, BVH boxes and shadow-ray offsets at 1e-6 and 1e6.
TEST_F(ExtremesTest, MeshImageIsInvariantUnderSceneScale) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 160, "height": 90},
    "camera": {"position": [0, 1.5, 4], "look_at": [0, 0, 0], "fov": 45}, "ambient": 0.2,
    "materials": {"m": {"color": [0.9, 0.6, 0.2], "ka": 0.2, "kd": 0.8, "ks": 0.4, "shininess": 50}},
    "objects": [{"type": "mesh", "generator": {"type": "torus_knot", "triangles": 20000}, "material": "m"}],
    "lights": [{"type": "directional", "direction": [-0.4, -1, -0.3], "intensity": 0.9}]})",
                               "<test>");
  expectScaleInvariant(scene);
}

TEST_F(ExtremesTest, HugeShininessAndLightOnTheSurface) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 32, "height": 32},
    "camera": {"position": [0, 3, 0.0001], "look_at": [0, 0, 0], "fov": 40},
    "ambient": 0.5,
    "materials": {"m": {"color": [1, 1, 1], "ka": 0.2, "kd": 0.5, "ks": 1, "shininess": 1e9}},
    "objects": [{"type": "plane", "material": "m"}],
    "lights": [{"type": "point", "position": [0, 0, 0], "intensity": 1, "attenuation": [1, 0, 0]}]
  })", "<test>");
  FrameStats stats;
  RenderedImage image = renderScene(scene, Precision::Float, 0, &stats);
  // The shader's own count, before it writes a non-finite sample as 0 (the image cannot show one).
  EXPECT_EQ(stats.nonFiniteSamples, 0u);
  // A light in the plane grazes every point (N.L = 0): only ambient. The pixel at the light's foot
  // point sees it at distance 0 and takes the limit along the normal: ambient + k_d I / a0 + the
  // specular peak (R.V = 1 there only in the limit; any value in [0, k_s] is right).
  EXPECT_NEAR(pixel(image, 2, 2).x, 0.1, 1e-6);
  for (Precision p : {Precision::Float, Precision::Double}) {
    RenderedImage again = renderScene(scene, p);
    EXPECT_NEAR(pixel(again, 30, 5).x, 0.1, 1e-6);
  }
}

TEST_F(ExtremesTest, GrazingViewOfAPlaneHasNoHoles) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 64, "height": 64},
    "camera": {"position": [0, 1e-4, 0], "look_at": [0, 0, -1], "fov": 10},
    "ambient": 1,
    "materials": {"m": {"color": 1, "ka": 1, "kd": 0}},
    "background": 0,
    "objects": [{"type": "plane", "material": "m"}]
  })", "<test>");
  RenderedImage image = renderScene(scene);
  // Every pixel below the horizon sees the plane (value 1), every pixel above sees background (0).
  for (uint32_t y = 0; y < 64; ++y) {
    Ray3 ray = cameraRay(scene, 31, y);
    double want = ray.direction.y < -1e-6 ? 1.0 : (ray.direction.y > 1e-6 ? 0.0 : -1.0);
    if (want < 0) continue;
    EXPECT_EQ(pixel(image, 31, y).x, want) << "row " << y;
  }
}

}  // namespace
}  // namespace vkm::test
