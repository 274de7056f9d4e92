// The engine against a minimal one-file shader on the same device and scene, interleaved frame by
// frame so machine noise hits both alike: minimal_spheres.comp on scenes/spheres.json (1920x1080,
// 1 spp), or with --sdf minimal_sdf.comp, a one-file sphere tracer, on the all-SDF scene
// (scenes/bench_sdf.json with its ground an SDF plane, marched too). Prints medians of the
// dispatch time (GPU timestamps), their ratio, and the largest pixel difference between the two
// images (they compute the same thing, up to where two marches stop).
//   bench_minimal [--frames N] [--scene FILE] [--sdf] [--save PREFIX]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "bench_support.h"
#include "cli/device_option.h"
#include "io/image_writer.h"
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

// A minimal shader from tests/bench: its program (binding 0 the RGBA float image, then `bindings`),
// its image, its timed dispatch.
class MinimalShader {
 public:
  MinimalShader(const Context& ctx, const SceneDesc& scene, const std::string& file,
                std::initializer_list<BindingSpec> more)
      : ctx_(ctx), width_(scene.width), height_(scene.height) {
    std::ifstream in(VKMARCH_SOURCE_DIR "/tests/bench/" + file);
    std::stringstream text;
    text << in.rdbuf();
    CompiledShader shader = compileShader({file, {}, "", text.str()});
    std::vector<BindingSpec> bindings{{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}};
    bindings.insert(bindings.end(), more.begin(), more.end());
    program_ = std::make_unique<ComputeProgram>(ctx, shader.spirv, bindings, 0, std::span<const uint32_t>{}, "minimal");
    pixels_ = Buffer(ctx, size_t(width_) * height_ * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Readback, "pixels");
    program_->bindBuffer(0, pixels_.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    timestamps_ = TimestampPool(ctx, 2);
  }

  // One frame; returns the dispatch's GPU milliseconds.
  double render() { return bench::timedDispatch(ctx_, *program_, timestamps_, width_, height_); }

  // RGBA floats of the last frame.
  const float* pixels() {
    pixels_.invalidate();
    return static_cast<const float*>(pixels_.mapped());
  }

 protected:
  // A buffer of `bytes` at `binding`, written once.
  Buffer constant(uint32_t binding, const void* bytes, size_t size, VkBufferUsageFlags usage, VkDescriptorType type) {
    Buffer b(ctx_, size, usage, MemoryUse::Upload, "minimal input");
    b.write(bytes, size);
    program_->bindBuffer(binding, b.handle(), type);
    return b;
  }

 private:
  const Context& ctx_;
  uint32_t width_, height_;
  std::unique_ptr<ComputeProgram> program_;
  Buffer pixels_;
  TimestampPool timestamps_;
};

// The camera's rays as both minimal shaders take them: eye, right and up scaled to the field of
// view, forward.
template <typename Params>
void setCamera(Params& params, const SceneDesc& scene) {
  CameraBasis cam = cameraBasis(scene.camera);
  double aspect = double(scene.width) / scene.height;
  set4(params.right, cam.right * cam.tanHalfFov * aspect);
  set4(params.up, cam.up * cam.tanHalfFov);
  set4(params.forward, cam.forward);
  params.size[0] = scene.width;
  params.size[1] = scene.height;
}

// The spheres scene's shader (minimal_spheres.comp): spheres from a buffer, the ground y = 0.
class MinimalRenderer : public MinimalShader {
 public:
  MinimalRenderer(const Context& ctx, const SceneDesc& scene)
      : MinimalShader(ctx, scene, "minimal_spheres.comp",
                      {{1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER}}) {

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
    MinimalParams params{};
    setCamera(params, scene);
    set4(params.eye, scene.camera.position, double(spheres.size()));
    set4(params.light, scene.lights.at(0).position);
    set4(params.lightColor, scene.lights.at(0).intensity);
    set4(params.ambient, scene.ambient);
    set4(params.background, scene.background);
    set4(params.ground, ground->color, ground->ka);
    set4(params.groundKd, glm::dvec3(ground->kd, 0, 0));

    spheres_ = constant(1, spheres.data(), spheres.size() * sizeof(MinimalSphere), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                        VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    params_ = constant(2, &params, sizeof(params), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
  }

 private:
  Buffer spheres_, params_;
};

// The all-SDF scene's sphere tracer (minimal_sdf.comp): its shapes are in the shader, its camera,
// light and materials come from the scene.
struct MinimalSdfParams {
  float eye[4], right[4], up[4], forward[4], light[4], lightColor[4], ambient[4], background[4];
  float colorKa[4][4], specularKs[4][4], kdShininess[4][4];
  uint32_t size[4];
};

class MinimalSdfRenderer : public MinimalShader {
 public:
  MinimalSdfRenderer(const Context& ctx, const SceneDesc& scene)
      : MinimalShader(ctx, scene, "minimal_sdf.comp", {{1, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER}}) {
    if (scene.sdfObjects.size() != 4 || !scene.primitives.empty() || scene.lights.size() != 1)
      throw std::runtime_error(scene.file + ": minimal_sdf.comp traces scenes/bench_sdf.json with its ground an SDF");
    MinimalSdfParams params{};
    setCamera(params, scene);
    set4(params.eye, scene.camera.position);
    set4(params.light, scene.lights[0].position);
    set4(params.lightColor, scene.lights[0].intensity);
    set4(params.ambient, scene.ambient);
    set4(params.background, scene.background);
    for (size_t i = 0; i < 4; ++i) {  // ground, blob, torus, box: the objects' order
      const MaterialDesc& m = scene.materials[scene.sdfObjects[i].material];
      set4(params.colorKa[i], m.color, m.ka);
      set4(params.specularKs[i], m.specularColor, m.ks);
      set4(params.kdShininess[i], glm::dvec3(m.kd, m.shininess, 0));
    }
    params_ = constant(1, &params, sizeof(params), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
  }

 private:
  Buffer params_;
};

// Interleaved frames of the engine and the minimal shader, and the report.
template <typename Minimal>
void compare(const Context& ctx, const SceneDesc& scene, const RenderSettings& settings, uint32_t frames,
             const std::string& label, const std::string& save) {
  Renderer engine(ctx, scene, settings);
  Minimal minimal(ctx, scene);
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
  if (!save.empty()) {  // both images, to look at the differences
    RenderedImage theirs{image.width, image.height, std::vector<float>(pixels * 3)};
    for (size_t p = 0; p < pixels; ++p)
      for (int c = 0; c < 3; ++c) theirs.rgb[p * 3 + c] = reference[p * 4 + c];
    writeImage(save + "_engine.png", image);
    writeImage(save + "_minimal.png", theirs);
  }
  double e = median(engineMs), m = median(minimalMs);
  std::printf("device: %s, driver %s\n", ctx.info().name.c_str(), ctx.info().driverInfo.c_str());
  std::printf("scene: %s, %ux%u, 1 spp, %u interleaved frames each\n", label.c_str(), image.width, image.height, frames);
  std::printf("engine  (specialised, tiled, counted) dispatch ms median %7.2f  min %7.2f\n", e, bench::minimum(engineMs));
  std::printf("minimal (one file, one dispatch)      dispatch ms median %7.2f  min %7.2f\n", m, bench::minimum(minimalMs));
  std::printf("ratio engine / minimal: %.3f\n", e / m);
  std::printf("image difference: max %.2e, %zu of %zu channel values differ by more than 1e-3\n", maxDiff, differing,
              pixels * 3);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"engine vs a minimal one-file shader on the spheres or the all-SDF scene"};
  uint32_t frames = 15;
  std::string scenePath;
  bool sdf = false;
  std::string save;
  DeviceChoice device;
  uint32_t tile = RenderSettings{}.tileSize;
  app.add_option("--tile", tile, "the engine's tile edge");
  app.add_option("--frames", frames, "interleaved frames of each");
  app.add_option("--scene", scenePath, "spheres: a scene of spheres, a ground plane y = 0 and one point light");
  app.add_flag("--sdf", sdf, "the all-SDF scene (bench_sdf.json, its ground marched) against a one-file sphere tracer");
  app.add_option("--save", save, "write PREFIX_engine.png and PREFIX_minimal.png");
  cli::addDeviceOption(app, device, "auto, cpu or an index");
  CLI11_PARSE(app, argc, argv);
  try {
    ContextOptions options;
    options.device = device;
    Context ctx(options);
    RenderSettings settings;
    settings.tileSize = tile;
    if (sdf) {
      std::string path = scenePath.empty() ? VKMARCH_SOURCE_DIR "/scenes/bench_sdf.json" : scenePath;
      // The ground as an SDF plane: every surface is marched, as in the one-file tracer.
      SceneOverrides ground{{"/objects/0", Json::parse(R"({"type": "sdf", "material": "floor", "shape": {"type": "plane"}})")}};
      compare<MinimalSdfRenderer>(ctx, loadScene(path, ground), settings, frames, path + " (ground marched)", save);
    } else {
      std::string path = scenePath.empty() ? VKMARCH_SOURCE_DIR "/scenes/spheres.json" : scenePath;
      compare<MinimalRenderer>(ctx, loadScene(path), settings, frames, path, save);
    }
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_minimal: %s\n", ex.what());
    return 1;
  }
  return 0;
}
