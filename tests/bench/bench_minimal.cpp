// The engine against a minimal one-file shader (minimal_spheres.comp) on the same device, same
// scene (scenes/spheres.json, 1920x1080, 1 spp), interleaved frame by frame so machine noise hits
// both alike. Prints medians of the dispatch time (GPU timestamps), their ratio, and the largest
// pixel difference between the two images (they compute the same thing).
//   bench_minimal [--frames N] [--scene FILE]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "bench_support.h"
#include "cli/device_option.h"
#include "render/renderer.h"
#include "scene/camera_basis.h"
#include "scene/scene_loader.h"
#include "shader/compiler.h"
#include "vulkan/check.h"
#include "vulkan/compute_program.h"
#include "vulkan/context.h"
#include "vulkan/resources.h"

namespace {

using namespace vkm;
using bench::median;
using bench::set4;

struct MinimalSphere {
  float centerRadius[4], colorKa[4], specularKs[4], kdShininess[4];
};
struct MinimalParams {
  float eye[4], right[4], up[4], forward[4], light[4], lightColor[4], ambient[4], background[4], ground[4],
      groundKd[4];
  uint32_t size[4];
};

class MinimalRenderer {
 public:
  MinimalRenderer(const Context& ctx, const SceneDesc& scene, const std::string& shaderPath)
      : ctx_(ctx), width_(scene.width), height_(scene.height) {
    std::ifstream in(shaderPath);
    std::stringstream text;
    text << in.rdbuf();
    CompiledShader shader = compileShader({"minimal_spheres.comp", {}, "", text.str()});
    BindingSpec bindings[] = {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                              {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                              {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER}};
    program_ = std::make_unique<ComputeProgram>(ctx, shader.spirv, bindings, 0, std::span<const uint32_t>{}, "minimal");

    std::vector<MinimalSphere> spheres;
    const MaterialDesc* ground = &scene.materials[0];
    for (const PrimitiveDesc& p : scene.primitives) {
      const MaterialDesc& m = scene.materials[p.material];
      if (p.kind == PrimitiveKind::Plane) { ground = &m; continue; }
      MinimalSphere s{};
      set4(s.centerRadius, p.center, p.radius);
      set4(s.colorKa, m.color, m.ka);
      set4(s.specularKs, m.specularColor, m.ks);
      set4(s.kdShininess, glm::dvec3(m.kd, m.shininess, 0));
      spheres.push_back(s);
    }
    CameraBasis cam = cameraBasis(scene.camera);
    double aspect = double(width_) / height_;
    MinimalParams params{};
    set4(params.eye, scene.camera.position, double(spheres.size()));
    set4(params.right, cam.right * cam.tanHalfFov * aspect);
    set4(params.up, cam.up * cam.tanHalfFov);
    set4(params.forward, cam.forward);
    set4(params.light, scene.lights.at(0).position);
    set4(params.lightColor, scene.lights.at(0).intensity);
    set4(params.ambient, scene.ambient);
    set4(params.background, scene.background);
    set4(params.ground, ground->color, ground->ka);
    set4(params.groundKd, glm::dvec3(ground->kd, 0, 0));
    params.size[0] = width_;
    params.size[1] = height_;

    pixels_ = Buffer(ctx, size_t(width_) * height_ * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Readback, "pixels");
    spheres_ = Buffer(ctx, spheres.size() * sizeof(MinimalSphere), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload,
                      "spheres");
    spheres_.write(spheres.data(), spheres.size() * sizeof(MinimalSphere));
    params_ = Buffer(ctx, sizeof(params), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload, "params");
    params_.write(&params, sizeof(params));
    program_->bindBuffer(0, pixels_.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    program_->bindBuffer(1, spheres_.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    program_->bindBuffer(2, params_.handle(), VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
    timestamps_ = TimestampPool(ctx, 2);
  }

  // One frame; returns the dispatch's GPU milliseconds.
  double render() { return bench::timedDispatch(ctx_, *program_, timestamps_, width_, height_); }

  // RGBA floats of the last frame.
  const float* pixels() {
    pixels_.invalidate();
    return static_cast<const float*>(pixels_.mapped());
  }

 private:
  const Context& ctx_;
  uint32_t width_, height_;
  std::unique_ptr<ComputeProgram> program_;
  Buffer pixels_, spheres_, params_;
  TimestampPool timestamps_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"engine vs a minimal one-file shader on the spheres scene"};
  uint32_t frames = 15;
  std::string scenePath = VKMARCH_SOURCE_DIR "/scenes/spheres.json";
  DeviceChoice device;
  uint32_t tile = RenderSettings{}.tileSize;
  app.add_option("--tile", tile, "the engine's tile edge");
  app.add_option("--frames", frames, "interleaved frames of each");
  app.add_option("--scene", scenePath, "a scene of spheres, a ground plane y = 0 and one point light");
  cli::addDeviceOption(app, device, "auto, cpu or an index");
  CLI11_PARSE(app, argc, argv);
  try {
    SceneDesc scene = loadScene(scenePath);
    ContextOptions options;
    options.device = device;
    Context ctx(options);
    RenderSettings settings;
    settings.tileSize = tile;
    Renderer engine(ctx, scene, settings);
    MinimalRenderer minimal(ctx, scene, VKMARCH_SOURCE_DIR "/tests/bench/minimal_spheres.comp");
    FrameStats stats;
    RenderedImage image = engine.render(&stats);  // warm-up: llvmpipe compiles on first dispatch
    minimal.render();
    std::vector<double> engineMs, minimalMs;
    for (uint32_t i = 0; i < frames; ++i) {
      image = engine.render(&stats);
      engineMs.push_back(stats.dispatchGpuMs);
      minimalMs.push_back(minimal.render());
    }
    double maxDiff = 0;
    size_t differing = 0, pixels = size_t(image.width) * image.height;
    const float* reference = minimal.pixels();
    for (size_t p = 0; p < pixels; ++p)
      for (int c = 0; c < 3; ++c) {
        double d = std::abs(double(image.rgb[p * 3 + c]) - double(reference[p * 4 + c]));
        maxDiff = std::max(maxDiff, d);
        if (d > 1e-3) ++differing;
      }
    double e = median(engineMs), m = median(minimalMs);
    std::printf("device: %s, driver %s\n", ctx.info().name.c_str(), ctx.info().driverInfo.c_str());
    std::printf("scene: %s, %ux%u, 1 spp, %u interleaved frames each\n", scenePath.c_str(), image.width, image.height,
                frames);
    std::printf("engine  (specialised, tiled, counted) dispatch ms median %7.2f  min %7.2f\n", e,
                bench::minimum(engineMs));
    std::printf("minimal (one file, one dispatch)      dispatch ms median %7.2f  min %7.2f\n", m,
                bench::minimum(minimalMs));
    std::printf("ratio engine / minimal: %.3f\n", e / m);
    std::printf("image difference: max %.2e, %zu of %zu channel values differ by more than 1e-3\n", maxDiff, differing,
                pixels * 3);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_minimal: %s\n", ex.what());
    return 1;
  }
  return 0;
}
