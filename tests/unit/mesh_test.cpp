// Meshes on the device: closest hits against a brute-force CPU intersector on random rays (same
// triangle, distance to 1e-5 relative), watertightness on shared edges and vertices, instancing,
// back faces, the ray-query backend against the BVH, a closed-form flat triangle, and a mesh
// larger than lavapipe's 128 MiB storage-buffer range.
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <memory>
#include <random>
#include <set>

#include "core/error.h"
#include "mesh/mesh_generator.h"
#include "mesh/triangle_mesh.h"
#include "render/mesh_buffers.h"
#include "scene/scene_loader.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

class MeshTest : public ValidationGuard {};

void addMesh(SceneDesc& scene, std::shared_ptr<const TriangleMesh> mesh, std::vector<glm::dmat4> placements,
             std::optional<uint32_t> material = std::nullopt) {
  MeshDesc d;
  d.source = mesh->source;
  d.mesh = std::move(mesh);
  d.materials = {material.value_or(0)};
  scene.meshes.push_back(d);
  for (const glm::dmat4& m : placements) {
    MeshInstanceDesc inst;
    inst.mesh = static_cast<uint32_t>(scene.meshes.size() - 1);
    inst.worldFromObject = m;
    inst.material = material;
    scene.meshInstances.push_back(inst);
  }
}

struct CpuHit {
  bool hit = false;
  double t = 1e300, second = 1e300;  // the closest and the next closest other triangle
  uint32_t triangle = 0, instance = 0;
};

// Brute force in double: every triangle of every instance (Moller-Trumbore in object space).
CpuHit bruteForce(const SceneDesc& scene, const Ray3& ray) {
  CpuHit best;
  uint32_t firstTriangle = 0;
  std::vector<uint32_t> firsts;
  for (const MeshDesc& m : scene.meshes) {
    firsts.push_back(firstTriangle);
    firstTriangle += static_cast<uint32_t>(m.mesh->triangles.size());
  }
  for (uint32_t i = 0; i < scene.meshInstances.size(); ++i) {
    const MeshInstanceDesc& inst = scene.meshInstances[i];
    const TriangleMesh& mesh = *scene.meshes[inst.mesh].mesh;
    glm::dmat4 inv = glm::inverse(inst.worldFromObject);
    glm::dvec3 o(inv * glm::dvec4(ray.origin, 1)), d(inv * glm::dvec4(ray.direction, 0));
    for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      glm::dvec3 a(mesh.positions[mesh.triangles[t].x]), b(mesh.positions[mesh.triangles[t].y]),
          c(mesh.positions[mesh.triangles[t].z]);
      glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
      double det = glm::dot(e1, p);
      if (std::abs(det) < 1e-300) continue;
      glm::dvec3 s = o - a, q = glm::cross(s, e1);
      double u = glm::dot(s, p) / det, v = glm::dot(d, q) / det, dist = glm::dot(e2, q) / det;
      if (u < 0 || v < 0 || u + v > 1 || dist <= 0) continue;
      if (dist < best.t) {
        best.second = best.t;
        best = {true, dist, best.second, firsts[inst.mesh] + t, i};
      } else if (dist < best.second) {
        best.second = dist;
      }
    }
  }
  return best;
}

SceneDesc instancedScene() {
  SceneDesc scene = parseScene("{}", "<test>");
  addMesh(scene, std::make_shared<TriangleMesh>(torusKnot(4000)),
          {glm::dmat4(1.0), glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, -3)) *
                                glm::rotate(glm::dmat4(1.0), 0.7, glm::dvec3(1, 0, 0))});
  addMesh(scene, std::make_shared<TriangleMesh>(icosphere(3)),
          {glm::translate(glm::dmat4(1.0), glm::dvec3(2.5, 0.5, -1)) * glm::scale(glm::dmat4(1.0), glm::dvec3(0.5, 1.2, 0.8))});
  return scene;
}

TEST_F(MeshTest, HitsMatchBruteForceOnRandomRays) {
  SceneDesc scene = instancedScene();
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Ray3> rays;
  for (int i = 0; i < 1500; ++i) {
    glm::dvec3 o = 7.0 * glm::normalize(glm::dvec3{u(rng), u(rng), u(rng)}) + glm::dvec3(1, 0, -1.5);
    glm::dvec3 target = glm::dvec3{1.5 * u(rng) + 1, 1.5 * u(rng), 2.5 * u(rng) - 1.5};
    rays.push_back({o, (target - o) * (0.5 + 0.5 * (u(rng) + 1))});  // not unit length
  }
  for (MeshFetch fetch : {MeshFetch::Texels, MeshFetch::Addresses})
  for (Precision p : {Precision::Float, Precision::Double}) {
    SCOPED_TRACE(fetch == MeshFetch::Texels ? "texel buffers" : "device addresses");
    std::vector<ProbeResult> got = probe(scene, rays, p, false, fetch);
    size_t hits = 0, ambiguous = 0;
    uint32_t meshBase = 0;  // no analytic or SDF objects: instance ids start at 0
    for (size_t i = 0; i < rays.size(); ++i) {
      CpuHit want = bruteForce(scene, rays[i]);
      ASSERT_EQ(got[i].hit, want.hit) << "ray " << i << (p == Precision::Double ? " double" : " float");
      EXPECT_EQ(got[i].anyHit, want.hit) << i;
      if (!want.hit) continue;
      ++hits;
      EXPECT_NEAR(got[i].t, want.t, 1e-5 * want.t) << "ray " << i;
      EXPECT_EQ(got[i].primitive, meshBase + want.instance) << "ray " << i;
      // The same triangle, unless another lies within the tolerance (a shared edge).
      if (want.second - want.t < 1e-5 * want.t) {
        ++ambiguous;
      } else {
        EXPECT_EQ(got[i].triangle, want.triangle) << "ray " << i;
      }
    }
    EXPECT_GT(hits, 500u);
    EXPECT_LT(ambiguous, hits / 20);
  }
}

// Every BVH quality (Morton order, binned SAH with 16 and 32 bins) and node width (binary, and
// 4-wide with quantised boxes) is a different tree over the same triangles, never a different
// answer: each finds what brute force finds (ray by ray), and renders mesh.json (in packets) as
// the balanced binary tree, the reference path, does.
TEST_F(MeshTest, EveryBvhQualityFindsTheSameHits) {
  SceneDesc scene = instancedScene();
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Ray3> rays;
  for (int i = 0; i < 800; ++i) {
    glm::dvec3 o = 7.0 * glm::normalize(glm::dvec3{u(rng), u(rng), u(rng)}) + glm::dvec3(1, 0, -1.5);
    rays.push_back({o, glm::dvec3{1.5 * u(rng) + 1, 1.5 * u(rng), 2.5 * u(rng) - 1.5} - o});
  }
  std::vector<float> images[6];
  const BvhQuality qualities[3] = {BvhQuality::Balanced, BvhQuality::Fast, BvhQuality::High};
  for (int k = 0; k < 6; ++k) {
    const int q = k % 3;
    const uint32_t width = k < 3 ? 2 : 4;
    SCOPED_TRACE("quality " + std::to_string(int(qualities[q])) + ", width " + std::to_string(width));
    scene.quality.bvhQuality = qualities[q];
    scene.quality.bvhWidth = width;
    std::vector<ProbeResult> got = probe(scene, rays, Precision::Float);
    size_t hits = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      CpuHit want = bruteForce(scene, rays[i]);
      ASSERT_EQ(got[i].hit, want.hit) << "ray " << i;
      if (!want.hit) continue;
      ++hits;
      EXPECT_NEAR(got[i].t, want.t, 1e-5 * want.t) << "ray " << i;
      if (want.second - want.t >= 1e-5 * want.t) EXPECT_EQ(got[i].triangle, want.triangle) << "ray " << i;
    }
    EXPECT_GT(hits, 250u);
    SceneDesc file = loadScene(sourcePath("../scenes/mesh.json"));
    file.quality.bvhQuality = qualities[q];
    file.quality.bvhWidth = width;
    RenderSettings settings;
    settings.width = 160, settings.height = 90;
    Renderer renderer(gpu(), file, settings);
    EXPECT_EQ(renderer.setupStats().meshBvhWidth, width);
    images[k] = renderer.render().rgb;
  }
  for (int k = 1; k < 6; ++k) {
    size_t differ = 0;
    for (size_t i = 0; i < images[0].size(); ++i) differ += std::abs(images[k][i] - images[0][i]) > 1e-5f;
    EXPECT_EQ(differ, 0u) << "quality " << int(qualities[k % 3]) << ", width " << (k < 3 ? 2 : 4)
                          << " against balanced binary";
  }
}

// Rays aimed exactly at the vertices and edge midpoints of a closed mesh, from outside: with the
// watertight test none slips through (a miss would show the background behind the sphere), nor
// past a box: binary boxes or quantised 4-wide ones.
TEST_F(MeshTest, RaysThroughSharedEdgesAndVerticesNeverMiss) {
  SceneDesc scene = parseScene("{}", "<test>");
  auto ball = std::make_shared<TriangleMesh>(icosphere(3));
  addMesh(scene, ball, {glm::dmat4(1.0)});
  std::vector<Ray3> rays;
  auto aim = [&](glm::dvec3 target) {
    glm::dvec3 o = 3.0 * glm::normalize(target + glm::dvec3(0.01, 0.02, 0.03));
    rays.push_back({o, target - o});
  };
  for (glm::vec3 v : ball->positions) aim(glm::dvec3(v));
  for (const glm::uvec3& t : ball->triangles)
    for (int k = 0; k < 3; ++k) aim(0.5 * (glm::dvec3(ball->positions[t[k]]) + glm::dvec3(ball->positions[t[(k + 1) % 3]])));
  // And along the axes through a flat grid's vertices and edges, where the test's shear is exact.
  SceneDesc grid = parseScene("{}", "<test>");
  auto sheet = std::make_shared<TriangleMesh>();
  const int n = 16;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) sheet->positions.emplace_back(float(x) / n, float(y) / n, 0.0f);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
      sheet->triangles.push_back({a, b, d});
      sheet->triangles.push_back({a, d, c});
    }
  sheet->triangleMaterial.assign(sheet->triangles.size(), 0);
  sheet->materials.emplace_back();
  addMesh(grid, sheet, {glm::dmat4(1.0)});
  std::vector<Ray3> gridRays;
  for (int y = 1; y < 2 * n; ++y)
    for (int x = 1; x < 2 * n; ++x) gridRays.push_back({glm::dvec3(x * 0.5 / n, y * 0.5 / n, 1.0), glm::dvec3(0, 0, -1)});
  for (uint32_t width : {4u, 2u})
  for (MeshFetch fetch : {MeshFetch::Texels, MeshFetch::Addresses})
  for (Precision p : {Precision::Float, Precision::Double}) {
    SCOPED_TRACE(std::string(fetch == MeshFetch::Texels ? "texel buffers" : "device addresses") + ", width " +
                 std::to_string(width));
    scene.quality.bvhWidth = grid.quality.bvhWidth = width;
    size_t misses = 0;
    for (const ProbeResult& r : probe(scene, rays, p, false, fetch)) misses += !r.hit;
    EXPECT_EQ(misses, 0u) << "of " << rays.size() << " rays at the sphere's vertices and edges";
    misses = 0;
    for (const ProbeResult& r : probe(grid, gridRays, p, false, fetch)) misses += !r.hit;
    EXPECT_EQ(misses, 0u) << "of " << gridRays.size() << " rays at the grid's vertices and edges";
  }
}

// Back faces are culled by the material that shades the hit: the instance's override where it
// has one, else the triangle's own. Every combination, on both mesh backends.
TEST_F(MeshTest, BackFacesAreCulledByTheShadingMaterial) {
  SceneDesc base = parseScene(R"({"materials": {"show": {"backfaces": "show"}, "cull": {"backfaces": "cull"}}})", "<test>");
  auto index = [&](const std::string& name) {
    for (uint32_t i = 0; i < base.materials.size(); ++i)
      if (base.materials[i].name == name) return i;
    ADD_FAILURE() << "no material " << name;
    return 0u;
  };
  const uint32_t show = index("show"), cull = index("cull");
  ASSERT_FALSE(base.materials[show].cullBackFaces);
  ASSERT_TRUE(base.materials[cull].cullBackFaces);
  struct Case {
    uint32_t triangleMaterial;
    std::optional<uint32_t> instanceMaterial;
    bool backHit;
  };
  const Case cases[] = {{show, std::nullopt, true}, {cull, std::nullopt, false}, {show, cull, false}, {cull, show, true}};
  std::vector<bool> backends{false};
  if (gpu().info().rayQuery) backends.push_back(true);
  for (bool rayQuery : backends)
    for (const Case& c : cases) {
      SCOPED_TRACE(std::string(rayQuery ? "ray query" : "bvh") + ", triangle material " + std::to_string(c.triangleMaterial) +
                   ", instance override " + (c.instanceMaterial ? std::to_string(*c.instanceMaterial) : "none"));
      SceneDesc scene = base;
      auto tri = std::make_shared<TriangleMesh>();
      tri->positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};  // counter-clockwise seen from +z
      tri->triangles = {{0, 1, 2}};
      tri->triangleMaterial = {0};
      tri->materials.emplace_back();
      MeshDesc d;
      d.mesh = tri;
      d.materials = {c.triangleMaterial};
      scene.meshes.push_back(d);
      MeshInstanceDesc inst;
      inst.mesh = 0;
      inst.material = c.instanceMaterial;
      scene.meshInstances.push_back(inst);
      std::vector<ProbeResult> got =
          probe(scene, {{{0, 0, 2}, {0, 0, -1}}, {{0, 0, -2}, {0, 0, 1}}}, Precision::Float, rayQuery);
      EXPECT_TRUE(got[0].hit) << "the front face";
      EXPECT_EQ(got[1].hit, c.backHit) << "the back face";
      if (got[0].hit) {
        EXPECT_NEAR(got[0].normal.z, 1.0, 1e-6) << "flat: the face normal";
      }
    }
}

TEST_F(MeshTest, RayQueryBackendAgreesWithTheBvh) {
  if (!gpu().info().rayQuery) GTEST_SKIP() << gpu().info().name << " has no VK_KHR_ray_query";
  SceneDesc scene = instancedScene();
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Ray3> rays;
  for (int i = 0; i < 600; ++i) {
    glm::dvec3 o = 7.0 * glm::normalize(glm::dvec3{u(rng), u(rng), u(rng)});
    rays.push_back({o, glm::normalize(glm::dvec3{1.5 * u(rng), 1.5 * u(rng), 2 * u(rng) - 1.5} - o)});
  }
  std::vector<ProbeResult> bvh = probe(scene, rays, Precision::Float);
  std::vector<ProbeResult> rq = probe(scene, rays, Precision::Float, true);
  size_t hits = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    CpuHit want = bruteForce(scene, rays[i]);
    if (want.hit && want.second - want.t < 1e-4 * want.t) continue;  // an edge: either triangle
    ASSERT_EQ(rq[i].hit, bvh[i].hit) << i;
    if (!bvh[i].hit) continue;
    ++hits;
    EXPECT_NEAR(rq[i].t, bvh[i].t, 1e-4 * bvh[i].t) << i;
    EXPECT_EQ(rq[i].primitive, bvh[i].primitive) << i;
    EXPECT_EQ(rq[i].triangle, bvh[i].triangle) << i;
    EXPECT_GT(glm::dot(rq[i].normal, bvh[i].normal), 0.9999) << i;
  }
  EXPECT_GT(hits, 150u);
}

// A flat triangle facing the camera under a directional light at 60 degrees: every covered pixel
// is k_a I_a C + k_d I C cos(60) exactly.
TEST_F(MeshTest, FlatTriangleHasTheClosedFormRadiance) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 32, "height": 32},
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 20},
    "ambient": 0.5, "background": 0,
    "materials": {"m": {"color": [0.8, 0.6, 0.4], "ka": 0.3, "kd": 0.7}},
    "lights": [{"type": "directional", "direction": [0, -0.8660254037844386, -0.5], "intensity": 2}]})",
                               "<test>");
  auto tri = std::make_shared<TriangleMesh>();
  tri->positions = {{-4, -4, 0}, {4, -4, 0}, {0, 4, 0}};
  tri->triangles = {{0, 1, 2}};
  tri->triangleMaterial = {0};
  tri->materials.emplace_back();
  addMesh(scene, tri, {glm::dmat4(1.0)}, 1u);
  for (Precision p : {Precision::Float, Precision::Double}) {
    RenderedImage image = renderScene(scene, p);
    glm::dvec3 c(0.8, 0.6, 0.4), want = 0.3 * 0.5 * c + 0.7 * 2.0 * 0.5 * c;
    for (uint32_t y = 8; y < 24; ++y)
      for (uint32_t x = 8; x < 24; ++x) {
        glm::dvec3 got = pixel(image, x, y);
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(got[k], want[k], 1e-5) << x << "," << y;
      }
  }
}

// The packet render pass (render_packets.comp) against the ray-by-ray one, on scenes it takes:
// `json` rendered both ways counts the same rays and gives every pixel the same colour, bit for
// bit (same box and triangle tests; a ray meeting two triangles at exactly the same t could pick
// either, which these scenes do not have); `minCovered` pixels in 1000 show the orange mesh. With
// `aovs`, also every auxiliary output and alpha (a transparent background), bit for bit.
void expectPacketsMatchRayByRay(const std::string& json, size_t minCovered, bool aovs = false) {
  SceneDesc scene = parseScene(json, "<test>");
  RenderedImage images[2];
  FrameStats stats[2];
  for (int k = 0; k < 2; ++k) {
    RenderSettings settings;
    settings.meshPackets = k == 0;
    settings.aovs = settings.transparentBackground = aovs;
    Renderer renderer(gpu(), scene, settings);
    if (k == 0 && !renderer.setupStats().meshPackets) GTEST_SKIP() << "no 8-lane subgroups on " << gpu().info().name;
    EXPECT_EQ(renderer.setupStats().meshPackets, k == 0);
    images[k] = renderer.render(&stats[k]);
  }
  EXPECT_EQ(stats[0].primaryRays, stats[1].primaryRays);
  EXPECT_EQ(stats[0].secondaryRays, stats[1].secondaryRays);
  EXPECT_GT(stats[0].secondaryRays, stats[0].primaryRays);  // several lights, most pixels lit
  ASSERT_EQ(images[0].rgb.size(), images[1].rgb.size());
  size_t differ = 0, covered = 0;
  float worst = 0;
  for (size_t i = 0; i < images[0].rgb.size(); ++i) {
    float d = std::abs(images[0].rgb[i] - images[1].rgb[i]);
    differ += d > 1e-6f;
    worst = std::max(worst, d);
  }
  for (size_t i = 0; i < images[0].rgb.size(); i += 3) covered += images[0].rgb[i] > 1.3f * images[0].rgb[i + 2];
  EXPECT_EQ(differ, 0u) << "largest difference " << worst;
  EXPECT_GT(covered * 1000, images[0].rgb.size() / 3 * minCovered);
  if (!aovs) return;
  const AovImage &a = images[0].aovs, &b = images[1].aovs;
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.normal, b.normal);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.albedo, b.albedo);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.alpha, b.alpha);
  std::set<uint32_t> ids(a.id.begin(), a.id.end());
  EXPECT_GE(ids.size(), 3u);  // the background (0), the floor and at least one mesh instance
  EXPECT_TRUE(ids.count(0u));
}

// One transformed mesh instance over an analytic floor, an analytic occluder, a point, a spot and
// a directional light, two samples a pixel, an image whose size is no multiple of the 8 x 4 packet;
// the colour alone, then with the AOVs and alpha.
TEST_F(MeshTest, PacketsRenderWhatRayByRayRenders) {
  const std::string scene = R"({
    "image": {"width": 101, "height": 67, "samples": 2},
    "camera": {"position": [0, 1.5, 5], "look_at": [0, 0.3, 0], "fov": 45},
    "background": [0.05, 0.05, 0.08], "ambient": 0.2,
    "materials": {"knot": {"color": [0.9, 0.5, 0.2], "ka": 0.2, "kd": 0.7, "ks": 0.5, "shininess": 40},
                  "floor": {"color": 0.7, "ka": 0.3, "kd": 0.7}},
    "objects": [
      {"type": "plane", "material": "floor", "point": [0, -1, 0]},
      {"type": "sphere", "center": [1.6, 1.6, 0.5], "radius": 0.35, "material": "floor"},
      {"type": "mesh", "generator": {"type": "torus_knot", "triangles": 20000, "p": 2, "q": 3, "tube": 0.3},
       "material": "knot", "transform": {"translate": [0, 0.2, 0], "rotate": [80, 0, 0], "scale": 0.8}}],
    "lights": [{"type": "point", "position": [2, 4, 3], "intensity": 0.8, "attenuation": [1, 0.05, 0.01]},
               {"type": "spot", "position": [-2, 3, 2], "direction": [0.5, -0.8, -0.4], "intensity": 0.6,
                "angle": 40, "exponent": 2},
               {"type": "directional", "direction": [-0.3, -1, -0.5], "intensity": 0.3}]})";
  expectPacketsMatchRayByRay(scene, 50);
  expectPacketsMatchRayByRay(scene, 50, true);  // with every AOV and alpha
}

// Several instances (one mesh twice, one with a material override, another mesh scaled
// unevenly): the top-level BVH walked as a packet too.
TEST_F(MeshTest, PacketsRenderInstancesWhatRayByRayRenders) {
  expectPacketsMatchRayByRay(R"({
    "image": {"width": 96, "height": 64},
    "camera": {"position": [0, 1.2, 6], "look_at": [0, 0.2, 0], "fov": 50},
    "background": [0.05, 0.05, 0.08], "ambient": 0.2,
    "materials": {"knot": {"color": [0.9, 0.5, 0.2], "ka": 0.2, "kd": 0.7, "ks": 0.4, "shininess": 30},
                  "blue": {"color": [0.2, 0.3, 0.9], "ka": 0.2, "kd": 0.8},
                  "floor": {"color": 0.7, "ka": 0.3, "kd": 0.7}},
    "objects": [
      {"type": "plane", "material": "floor", "point": [0, -1, 0]},
      {"type": "mesh", "generator": {"type": "torus_knot", "triangles": 8000, "tube": 0.3},
       "material": "knot", "transform": {"translate": [-1.6, 0.2, 0], "rotate": [80, 0, 0], "scale": 0.6}},
      {"type": "mesh", "generator": {"type": "torus_knot", "triangles": 8000, "tube": 0.3},
       "material": "blue", "transform": {"translate": [1.6, 0.2, -0.5], "rotate": [20, 40, 0], "scale": 0.6}},
      {"type": "mesh", "generator": {"type": "icosphere", "subdivisions": 3},
       "material": "knot", "transform": {"translate": [0, -0.2, 0.8], "scale": [0.7, 0.4, 0.5]}}],
    "lights": [{"type": "point", "position": [2, 4, 3], "intensity": 0.8},
               {"type": "directional", "direction": [-0.3, -1, -0.5], "intensity": 0.4}]})",
                             30);
}

// Auto reads through texel buffers exactly when the bound (4 texels per node, at most one node
// per triangle) fits the device's maxTexelBufferElements; forcing texels past it is an error.
TEST(MeshFetchChoice, TexelsOnlyWhereTheyFit) {
  SceneDesc scene = parseScene("{}", "<test>");
  DeviceInfo device;
  device.name = "test device";
  device.maxTexelBufferElements = 1u << 20;
  EXPECT_FALSE(useMeshTexels(MeshFetch::Auto, scene, device));  // no meshes
  auto ball = std::make_shared<TriangleMesh>(icosphere(3));
  addMesh(scene, ball, {glm::dmat4(1.0), glm::translate(glm::dmat4(1.0), glm::dvec3(3, 0, 0))});  // one mesh, twice
  uint32_t need = 4 * uint32_t(ball->triangleCount());
  device.maxTexelBufferElements = need;
  EXPECT_TRUE(useMeshTexels(MeshFetch::Auto, scene, device));
  EXPECT_TRUE(useMeshTexels(MeshFetch::Texels, scene, device));
  EXPECT_FALSE(useMeshTexels(MeshFetch::Addresses, scene, device));
  device.maxTexelBufferElements = need - 1;
  EXPECT_FALSE(useMeshTexels(MeshFetch::Auto, scene, device));
  try {
    useMeshTexels(MeshFetch::Texels, scene, device);
    ADD_FAILURE() << "texels past maxTexelBufferElements were accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Device);
    EXPECT_NE(std::string(e.what()).find("maxTexelBufferElements"), std::string::npos) << e.what();
  }
}

// Both ways of reading the BVH give the same image, bit for bit (same data, same arithmetic).
TEST_F(MeshTest, TexelAndAddressFetchesRenderTheSameImage) {
  SceneDesc scene = loadScene(sourcePath("../scenes/mesh.json"));
  std::vector<float> images[2];
  for (int k = 0; k < 2; ++k) {
    RenderSettings settings;
    settings.width = 192, settings.height = 108;
    settings.meshBackend = MeshBackend::Bvh;
    settings.meshFetch = k == 0 ? MeshFetch::Texels : MeshFetch::Addresses;
    Renderer renderer(gpu(), scene, settings);
    EXPECT_EQ(renderer.setupStats().meshFetch, k == 0 ? "texels" : "addresses");
    images[k] = renderer.render().rgb;
  }
  ASSERT_EQ(images[0].size(), images[1].size());
  size_t differ = 0, covered = 0;
  for (size_t i = 0; i < images[0].size(); ++i) differ += images[0][i] != images[1][i];
  for (size_t i = 0; i < images[0].size(); i += 3) covered += images[0][i] != images[0][0];
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(covered, images[0].size() / 3 / 10);  // the meshes are in the picture
}

// Mesh arrays written straight into mapped device memory (CPU devices) and through staging
// buffers copied on the queue (discrete GPUs, forced here) render the same image bit for bit,
// and the staged path really staged (an in-place write cannot stand in for it).
TEST_F(MeshTest, StagedAndInPlaceUploadsRenderTheSameImage) {
  SceneDesc scene = loadScene(sourcePath("../scenes/mesh.json"));
  std::vector<float> images[2];
  for (int k = 0; k < 2; ++k) {
    RenderSettings settings;
    settings.width = 160, settings.height = 90;
    settings.meshBackend = MeshBackend::Bvh;
    settings.meshUploads = k == 0 ? UploadPath::InPlace : UploadPath::Staged;
    Renderer renderer(gpu(), scene, settings);
    images[k] = renderer.render().rgb;
  }
  size_t differ = 0, covered = 0;
  for (size_t i = 0; i < images[0].size(); ++i) differ += images[0][i] != images[1][i];
  for (size_t i = 0; i < images[0].size(); i += 3) covered += images[0][i] != images[0][0];
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(covered, images[0].size() / 3 / 10);  // the meshes are in the picture

  UploadBatch batch(gpu(), UploadPath::Staged);
  ASSERT_TRUE(batch.staged());
  Buffer target;
  std::span<std::byte> bytes =
      batch.add(target, 1000, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, "staged test");
  EXPECT_NE(static_cast<void*>(bytes.data()), target.mapped()) << "the host writes a staging buffer, not the target";
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::byte(i * 7);
  batch.finish();
  Buffer readback(gpu(), 1000, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback, "staged test readback");
  gpu().submitAndWait([&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, 1000};
    vkCmdCopyBuffer(cmd, target.handle(), readback.handle(), 1, &region);
  });
  readback.invalidate();
  const auto* read = static_cast<const std::byte*>(readback.mapped());
  for (size_t i = 0; i < 1000; ++i) ASSERT_EQ(read[i], std::byte(i * 7)) << "byte " << i;
}

// Secondary rays leave a mesh hit by the mesh's own offset, whatever else the scene holds: an SDF
// object out of sight (under the ground) leaves every pixel as it was. Mesh ids follow the SDF
// ids, and a test by id once gave mesh hits the SDF's larger offset (one pixel of the knot read
// 0.046 with the SDF object, 0.208 without).
TEST_F(MeshTest, AnSdfObjectElsewhereLeavesMeshShadingAlone) {
  SceneDesc scene = loadScene(sourcePath("../scenes/mixed.json"));
  scene.sdfObjects.clear();
  SceneDesc hidden = parseScene(R"({"objects": [{"type": "sdf", "shape": {"type": "sphere", "radius": 0.01,
                                   "transform": {"translate": [0, -500, 0]}}}]})", "<test>");
  SceneDesc withSdf = scene;
  withSdf.sdfObjects = hidden.sdfObjects;
  RenderSettings settings;
  settings.width = 160, settings.height = 90;
  settings.meshPackets = false;  // both ray by ray (a scene with SDF objects is)
  std::vector<float> a = Renderer(gpu(), scene, settings).render().rgb, b = Renderer(gpu(), withSdf, settings).render().rgb;
  ASSERT_EQ(a.size(), b.size());
  size_t differ = 0;
  float worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    differ += std::abs(a[i] - b[i]) > 1e-3f;
    worst = std::max(worst, std::abs(a[i] - b[i]));
  }
  EXPECT_EQ(differ, 0u) << "largest difference " << worst;
}

// 2.9 million triangles: 139 MB of triangles alone, past maxStorageBufferRange (128 MiB); the
// arrays are read as texel buffers (8.7M texels) or through device addresses.
class LargeMeshTest : public MeshTest, public ::testing::WithParamInterface<MeshFetch> {};

TEST_P(LargeMeshTest, AMeshLargerThanTheStorageBufferRangeRenders) {
  SceneDesc scene = parseScene(R"({
    "image": {"width": 48, "height": 27},
    "camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 45},
    "background": 0, "ambient": 1,
    "materials": {"m": {"color": 1, "ka": 1, "kd": 0}},
    "objects": [{"type": "mesh", "generator": {"type": "torus_knot", "triangles": 2900000}, "material": "m"}]})",
                               "<test>");
  RenderSettings settings;
  settings.meshBackend = MeshBackend::Bvh;
  settings.meshFetch = GetParam();
  Renderer renderer(gpu(), scene, settings);
  EXPECT_EQ(renderer.setupStats().meshFetch, GetParam() == MeshFetch::Texels ? "texels" : "addresses");
  EXPECT_GT(renderer.setupStats().meshTriangles, 2850000u);
  EXPECT_GT(renderer.setupStats().meshGpuBytes, uint64_t(2) * 128 << 20);
  EXPECT_GT(uint64_t(renderer.setupStats().meshTriangles) * 48, gpu().info().maxStorageBufferRange);
  RenderedImage image = renderer.render();
  // The knot's tube at a pixel the brute-force intersector says it covers; the centre is a hole.
  size_t lit = 0;
  for (size_t i = 0; i < image.rgb.size(); i += 3) lit += image.rgb[i] > 0.5f;
  EXPECT_GT(lit, image.rgb.size() / 3 / 10);
  size_t checked = 0;
  for (uint32_t y = 1; y < image.height; y += 6)
    for (uint32_t x = 1; x < image.width; x += 9) {
      Ray3 ray = cameraRay(scene, x, y);
      bool covered = bruteForce(scene, ray).hit;
      EXPECT_EQ(pixel(image, x, y).x > 0.5, covered) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 20u);
}

INSTANTIATE_TEST_SUITE_P(BothFetches, LargeMeshTest, ::testing::Values(MeshFetch::Texels, MeshFetch::Addresses),
                         [](const auto& p) { return p.param == MeshFetch::Texels ? "Texels" : "Addresses"; });

}  // namespace
}  // namespace vkm::test
