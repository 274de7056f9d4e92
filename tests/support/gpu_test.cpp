#include "support/gpu_test.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>
#include <memory>

#include "gpu/gpu_scene.h"
#include "gpu/layout.h"
#include "render/mesh_buffers.h"
#include "render/scene_buffers.h"
#include "scene/camera_basis.h"
#include "scene/placement.h"
#include "shader/compiler.h"
#include "vulkan/compute_program.h"
#include "vulkan/resources.h"

namespace vkm::test {

Context& gpu() {
  static std::unique_ptr<Context> ctx = [] {
    ContextOptions options;
    options.validation = Validation::On;
    return std::make_unique<Context>(options);
  }();
  return *ctx;
}

namespace {

template <typename L>
std::vector<ProbeResult> runProbe(const SceneDesc& scene, const std::vector<Ray3>& rays, Precision precision,
                                  const char* entry = "probe/intersect.comp", uint32_t object = 0,
                                  bool rayQuery = false, MeshFetch fetch = MeshFetch::Auto) {
  Context& ctx = gpu();
  PlacedScene placed = placeScene(scene);
  FrameSetup frame{16, 16, 1};
  ShaderPlan features = scenePlan(scene, placed, precision);
  features.sdfStats = true;  // the probe reports the steps of each closest-hit march
  features.meshRayQuery = rayQuery;
  features.meshTexels = !rayQuery && useMeshTexels(fetch, scene, ctx.info());
  CompiledShader shader = compileShader({entry, features.defines(), features.sdfCode});
  std::vector<BindingSpec> bindings = sceneBindings(features);
  bindings.push_back({VKM_BINDING_PROBE_INPUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER});
  bindings.push_back({VKM_BINDING_PROBE_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER});
  ComputeProgram program(ctx, shader.spirv, bindings, 2 * sizeof(uint32_t), sceneSpecialization(scene, placed, frame, features),
                         "probe");
  SceneBuffers buffers(ctx, scene, placed, features, frame);
  buffers.bind(program);

  using R = typename L::real;
  std::vector<typename L::ProbeRay> input;
  for (const Ray3& r : rays)
    input.push_back({{R(r.origin.x), R(r.origin.y), R(r.origin.z), 0},
                     {R(r.direction.x), R(r.direction.y), R(r.direction.z), 0}});
  Buffer in(ctx, input.size() * sizeof(input[0]), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload, "probe rays");
  in.write(input.data(), input.size() * sizeof(input[0]));
  Buffer out(ctx, rays.size() * sizeof(typename L::ProbeHit), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Readback,
             "probe hits");
  program.bindBuffer(VKM_BINDING_PROBE_INPUT, in.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  program.bindBuffer(VKM_BINDING_PROBE_OUTPUT, out.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  uint32_t push[2] = {static_cast<uint32_t>(rays.size()), object};
  uint32_t count = push[0];
  uint32_t groupSize = program.interface().workgroupSize[0];
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    program.bind(cmd);
    program.pushConstants(cmd, push, sizeof(push));
    vkCmdDispatch(cmd, (count + groupSize - 1) / groupSize, 1, 1);
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0,
                         nullptr, 0, nullptr);
  });
  out.invalidate();
  std::vector<ProbeResult> results;
  const auto* hits = static_cast<const typename L::ProbeHit*>(out.mapped());
  for (uint32_t i = 0; i < count; ++i) {
    const auto& h = hits[i];
    results.push_back({h.primitive != VKM_NO_HIT, h.primitive, h.anyHit != 0, double(h.normalT.w),
                       glm::dvec3(h.normalT.x, h.normalT.y, h.normalT.z), h.steps, h.triangle});
  }
  return results;
}

}  // namespace

std::vector<ProbeResult> probe(const SceneDesc& scene, const std::vector<Ray3>& rays, Precision precision,
                               bool rayQuery, MeshFetch fetch) {
  const char* entry = "probe/intersect.comp";
  return precision == Precision::Double ? runProbe<gpu::LayoutD>(scene, rays, precision, entry, 0, rayQuery, fetch)
                                        : runProbe<gpu::LayoutF>(scene, rays, precision, entry, 0, rayQuery, fetch);
}

std::vector<ProbeResult> probeSpawn(const SceneDesc& scene, const std::vector<Ray3>& rays, Precision precision) {
  const char* entry = "probe/spawn.comp";
  return precision == Precision::Double ? runProbe<gpu::LayoutD>(scene, rays, precision, entry)
                                        : runProbe<gpu::LayoutF>(scene, rays, precision, entry);
}

std::vector<double> probeSdf(const SceneDesc& scene, uint32_t object, const std::vector<glm::dvec3>& points,
                             Precision precision) {
  std::vector<Ray3> rays;
  for (glm::dvec3 p : points) rays.push_back({p, glm::dvec3(0, 0, 1)});
  std::vector<ProbeResult> r = precision == Precision::Double
                                   ? runProbe<gpu::LayoutD>(scene, rays, precision, "probe/sdf_distance.comp", object)
                                   : runProbe<gpu::LayoutF>(scene, rays, precision, "probe/sdf_distance.comp", object);
  std::vector<double> d;
  for (const ProbeResult& x : r) d.push_back(x.t);
  return d;
}

RenderedImage renderScene(const SceneDesc& scene, Precision precision, uint32_t spp, FrameStats* stats,
                          bool sdfStats) {
  RenderSettings settings;
  settings.sdfStats = sdfStats;
  settings.precision = precision;
  settings.samplesPerPixel = spp;
  settings.tileSize = 64;  // several tiles even for small test images
  Renderer renderer(gpu(), scene, settings);
  return renderer.render(stats);
}

Ray3 cameraRay(const SceneDesc& scene, double x, double y) {
  CameraBasis cam = cameraBasis(scene.camera);
  double aspect = double(scene.width) / double(scene.height);
  double nx = 2.0 * (x + 0.5) / scene.width - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / scene.height;
  return {scene.camera.position,
          glm::normalize(cam.forward + nx * cam.tanHalfFov * aspect * cam.right + ny * cam.tanHalfFov * cam.up)};
}

std::string sourcePath(const std::string& relative) { return std::string(VKMARCH_TEST_SOURCE_DIR) + "/" + relative; }

glm::dvec3 pixel(const RenderedImage& image, uint32_t x, uint32_t y) {
  size_t i = (size_t(y) * image.width + x) * 3;
  return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}

}  // namespace vkm::test
