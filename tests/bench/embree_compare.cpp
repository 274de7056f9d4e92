// vkmarch's mesh path against Embree 3 on the same machine, same scene (scenes/bench_mesh.json:
// a 1M-triangle torus knot at 1920x1080, one directional light, hard shadows), interleaved frame
// by frame. Embree traces the same primary and shadow rays with rtcIntersect1 + rtcOccluded1 and
// Lambert shading on `--threads` threads (2 by default, the machine's cores); vkmarch renders the
// frame on its device. Prints BVH build times, medians of the frame time, Mrays/s, the ratio (of
// the medians, and of the fastest frames), and how many pixels differ in hit / shadow
// classification.
//   embree_compare [--frames N] [--scene FILE] [--threads T] [--mesh-backend bvh|rayquery]
#include <CLI/CLI.hpp>
#include <embree3/rtcore.h>

#include <glm/gtc/matrix_inverse.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "bench_support.h"
#include "core/timer.h"
#include "mesh/triangle_mesh.h"
#include "render/renderer.h"
#include "scene/camera_basis.h"
#include "scene/scene_loader.h"
#include "vulkan/context.h"

namespace {

using namespace vkm;
using bench::median;

class EmbreeRenderer {
 public:
  EmbreeRenderer(const SceneDesc& scene, unsigned threads) : scene_(scene), threads_(threads) {
    std::string config = "threads=" + std::to_string(threads);
    device_ = rtcNewDevice(config.c_str());
    if (!device_) throw std::runtime_error("rtcNewDevice failed");
    Stopwatch watch;
    rtc_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(rtc_, RTC_BUILD_QUALITY_MEDIUM);
    for (const MeshInstanceDesc& inst : scene.meshInstances) {
      const TriangleMesh& mesh = *scene.meshes[inst.mesh].mesh;
      RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), mesh.positions.size()));
      for (size_t i = 0; i < mesh.positions.size(); ++i) {
        glm::dvec3 p(inst.worldFromObject * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0));
        v[3 * i] = float(p.x), v[3 * i + 1] = float(p.y), v[3 * i + 2] = float(p.z);
      }
      auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.triangles.size()));
      for (size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) idx[3 * t + k] = mesh.triangles[t][k];
      rtcCommitGeometry(geom);
      rtcAttachGeometry(rtc_, geom);
      rtcReleaseGeometry(geom);
    }
    rtcCommitScene(rtc_);
    buildMs_ = watch.ms();
    image_.resize(size_t(scene.width) * scene.height * 3);
  }
  ~EmbreeRenderer() {
    rtcReleaseScene(rtc_);
    rtcReleaseDevice(device_);
  }

  double buildMs() const { return buildMs_; }
  const std::vector<float>& image() const { return image_; }

  // One frame; returns the rays traced.
  uint64_t render() {
    CameraBasis cam = cameraBasis(scene_.camera);
    const uint32_t w = scene_.width, h = scene_.height;
    double aspect = double(w) / double(h);
    const LightDesc& light = scene_.lights.at(0);
    glm::vec3 toLight = glm::normalize(glm::vec3(-light.direction));
    const MaterialDesc& m = scene_.materials[scene_.meshInstances[0].material.value_or(0)];
    glm::vec3 color(m.color), ambient(scene_.ambient), intensity(light.intensity), background(scene_.background);
    std::atomic<uint32_t> nextRow{0};
    std::atomic<uint64_t> rays{0};
    auto work = [&] {
      uint64_t local = 0;
      RTCIntersectContext context;
      for (uint32_t y; (y = nextRow.fetch_add(1)) < h;) {
        for (uint32_t x = 0; x < w; ++x) {
          double nx = 2.0 * (x + 0.5) / w - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / h;
          glm::vec3 d(cam.forward + nx * cam.tanHalfFov * aspect * cam.right + ny * cam.tanHalfFov * cam.up);
          d = glm::normalize(d);
          RTCRayHit rh{};
          rh.ray.org_x = float(scene_.camera.position.x), rh.ray.org_y = float(scene_.camera.position.y);
          rh.ray.org_z = float(scene_.camera.position.z);
          rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
          rh.ray.tnear = 0, rh.ray.tfar = INFINITY, rh.ray.mask = ~0u;
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rtcInitIntersectContext(&context);
          rtcIntersect1(rtc_, &context, &rh);
          ++local;
          glm::vec3 c = background;
          if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
            glm::vec3 n = glm::normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
            if (glm::dot(n, d) > 0) n = -n;
            c = color * float(m.ka) * ambient;
            float nl = glm::dot(n, toLight);
            if (nl > 0) {
              glm::vec3 p = glm::vec3(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z) + rh.ray.tfar * d;
              RTCRay shadow{};
              glm::vec3 o = p + 1e-4f * n;
              shadow.org_x = o.x, shadow.org_y = o.y, shadow.org_z = o.z;
              shadow.dir_x = toLight.x, shadow.dir_y = toLight.y, shadow.dir_z = toLight.z;
              shadow.tnear = 0, shadow.tfar = INFINITY, shadow.mask = ~0u;
              rtcInitIntersectContext(&context);
              rtcOccluded1(rtc_, &context, &shadow);
              ++local;
              if (shadow.tfar >= 0) c += color * float(m.kd) * nl * intensity;
            }
          }
          float* out = &image_[(size_t(y) * w + x) * 3];
          out[0] = c.x, out[1] = c.y, out[2] = c.z;
        }
      }
      rays += local;
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads_; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    return rays;
  }

 private:
  const SceneDesc& scene_;
  unsigned threads_;
  RTCDevice device_ = nullptr;
  RTCScene rtc_ = nullptr;
  double buildMs_ = 0;
  std::vector<float> image_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vkmarch's mesh path against Embree 3 on the same scene"};
  uint32_t frames = 7;
  unsigned threads = 2;
  std::string scenePath = std::string(VKMARCH_SOURCE_DIR) + "/scenes/bench_mesh.json";
  std::string backend = "bvh";
  app.add_option("--frames", frames, "timed frames each")->check(CLI::Range(1u, 1000u));
  app.add_option("--scene", scenePath, "a scene with one mesh and one directional light");
  app.add_option("--threads", threads, "Embree's threads")->check(CLI::Range(1u, 256u));
  app.add_option("--mesh-backend", backend, "vkmarch's mesh backend")->check(CLI::IsMember({"bvh", "rayquery"}));
  CLI11_PARSE(app, argc, argv);
  try {
    SceneDesc scene = loadScene(scenePath);
    if (scene.meshInstances.empty() || scene.lights.empty() || scene.lights[0].kind != LightKind::Directional)
      throw std::runtime_error(scenePath + ": needs a mesh and a directional light first");
    Context ctx;
    RenderSettings settings;
    settings.meshBackend = backend == "rayquery" ? MeshBackend::RayQuery : MeshBackend::Bvh;
    Renderer ours(ctx, scene, settings);
    EmbreeRenderer embree(scene, threads);
    std::printf("scene %s: %llu triangles, %ux%u\n", scenePath.c_str(),
                static_cast<unsigned long long>(ours.setupStats().meshTriangles), scene.width, scene.height);
    std::printf("build ms: vkmarch BVH %.1f (binned SAH, CPU)%s, Embree %.1f (MEDIUM, %u threads)\n",
                ours.setupStats().bvhBuildMs,
                backend == "rayquery" ? (", driver structures " + std::to_string(ours.setupStats().accelBuildMs)).c_str() : "",
                embree.buildMs(), threads);
    RenderedImage image = ours.render();  // JIT
    embree.render();
    std::vector<double> oursMs, embreeMs;
    uint64_t oursRays = 0, embreeRays = 0;
    for (uint32_t i = 0; i < frames; ++i) {
      FrameStats f;
      image = ours.render(&f);
      oursMs.push_back(f.dispatchGpuMs);
      oursRays = f.rays();
      Stopwatch w;
      embreeRays = embree.render();
      embreeMs.push_back(w.ms());
    }
    double a = median(oursMs), b = median(embreeMs);
    std::printf("vkmarch (%s, %s): %.1f ms/frame, %.1f Mrays/s (%llu rays)\n", backend.c_str(), ctx.info().name.c_str(), a,
                double(oursRays) / (a * 1e-3) * 1e-6, static_cast<unsigned long long>(oursRays));
    std::printf("Embree 3 (rtcIntersect1 + rtcOccluded1, %u threads): %.1f ms/frame, %.1f Mrays/s (%llu rays)\n", threads,
                b, double(embreeRays) / (b * 1e-3) * 1e-6, static_cast<unsigned long long>(embreeRays));
    std::printf("ratio vkmarch / Embree: %.2f (medians of %u interleaved frames)\n", a / b, frames);
    // On a shared machine the fastest frame of each is the least disturbed one.
    double fastOurs = bench::minimum(oursMs), fastEmbree = bench::minimum(embreeMs);
    std::printf("fastest frames: vkmarch %.1f ms, Embree %.1f ms, ratio %.2f\n", fastOurs, fastEmbree,
                fastOurs / fastEmbree);
    // Agreement: pixels where one lit the surface and the other did not (hit or shadow differs).
    size_t differ = 0, pixels = size_t(scene.width) * scene.height;
    for (size_t p = 0; p < pixels; ++p) differ += std::abs(image.rgb[3 * p + 1] - embree.image()[3 * p + 1]) > 0.05f;
    std::printf("pixels that differ by more than 0.05: %zu of %zu (%.3f%%)\n", differ, pixels, 100.0 * double(differ) / double(pixels));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embree_compare: %s\n", e.what());
    return 1;
  }
  return 0;
}
