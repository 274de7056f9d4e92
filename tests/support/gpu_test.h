#pragma once
// Shared GPU test support: one validated Context per test binary (any validation message fails
// the test that caused it), a probe runner, and render helpers.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "render/renderer.h"
#include "scene/scene_desc.h"
#include "vulkan/context.h"

namespace vkm::test {

// The process-wide context, created on first use with validation on.
Context& gpu();

// Fails the current test if it produced validation messages.
class ValidationGuard : public ::testing::Test {
 protected:
  void SetUp() override { before_ = gpu().validationMessages(); }
  void TearDown() override { EXPECT_EQ(gpu().validationMessages(), before_) << "Vulkan validation messages"; }

 private:
  uint64_t before_ = 0;
};

struct ProbeResult {
  bool hit;
  uint32_t primitive;
  bool anyHit;
  double t;
  glm::dvec3 normal;
  uint32_t steps;     // sphere-tracing steps of the closest-hit query
  uint32_t triangle;  // mesh hits: the triangle's id (in scene order: meshes, then their triangles)
};

struct Ray3 {
  glm::dvec3 origin, direction;
};

// Traces rays through the scene with the shaders' intersection code (compute/probe/intersect.comp).
// rayQuery: meshes through the driver's acceleration structures instead of the project's BVH;
// fetch: how the BVH backend reads nodes and triangles.
std::vector<ProbeResult> probe(const SceneDesc& scene, const std::vector<Ray3>& rays, Precision precision,
                               bool rayQuery = false, MeshFetch fetch = MeshFetch::Auto);

// Spawns a ray at each ray's closest hit as secondary rays start (compute/probe/spawn.comp), in a
// pseudo-random direction of the hemisphere facing the incoming ray: anyHit is true when the
// spawned ray hits the primitive it left (a self-intersection), t is its hit distance.
std::vector<ProbeResult> probeSpawn(const SceneDesc& scene, const std::vector<Ray3>& rays, Precision precision);

// Distances of SDF object `object` at `points`, by the scene's generated code (probe/sdf_distance.comp).
std::vector<double> probeSdf(const SceneDesc& scene, uint32_t object, const std::vector<glm::dvec3>& points,
                             Precision precision);

// Renders a scene in-process at its own settings.
// sdfStats: count sphere-tracing steps (FrameStats::sdf, RenderedImage::sdfSteps).
RenderedImage renderScene(const SceneDesc& scene, Precision precision = Precision::Float, uint32_t spp = 0,
                          FrameStats* stats = nullptr, bool sdfStats = false);

// Camera ray through the centre of pixel (x, y), exactly as the shader builds it (in double).
Ray3 cameraRay(const SceneDesc& scene, double x, double y);

// Path of a test resource (tests/ folder of the source tree).
std::string sourcePath(const std::string& relative);

glm::dvec3 pixel(const RenderedImage& image, uint32_t x, uint32_t y);

}  // namespace vkm::test
