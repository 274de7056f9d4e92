// The engine's mesh path against minimal one-file shaders over the same packed BVH, same scene
// (scenes/bench_mesh.json), same device, interleaved frame by frame: what the engine's generality
// (instances, watertight triangles, the full shading model) costs, and what other shapes of
// traversal would gain. The shaders: minimal_mesh.comp (storage buffers, per-ray stack),
// minimal_mesh_texels.comp (texel buffers and select min/max, as the engine reads its BVH) and
// minimal_mesh_packet.comp (64-ray packets per subgroup, 8 a lane). Prints medians (and minima)
// of the dispatch times and the engine's ratio to each.
//   bench_mesh_minimal [--frames N] [--scene FILE] [--shader FILE]... [--image FILE]
//                      [--engine-shaders DIR]... [--no-minimal]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "bench_support.h"
#include "gpu/mesh_packing.h"
#include "io/image_writer.h"
#include "render/renderer.h"
#include "scene/camera_basis.h"
#include "scene/scene_loader.h"
#include "shader/compiler.h"
#include "vulkan/compute_program.h"
#include "vulkan/context.h"
#include "vulkan/resources.h"

namespace {

using namespace vkm;
using bench::median;
using bench::minimum;
using bench::set4;

struct Params {
  float eye[4], right[4], up[4], forward[4], toLight[4], color[4], light[4], ambient[4], background[4];
  uint32_t size[4];
};

class MinimalMesh {
 public:
  MinimalMesh(const Context& ctx, const SceneDesc& scene, const std::string& shaderPath)
      : ctx_(ctx), width_(scene.width), height_(scene.height) {
    if (scene.meshInstances.size() != 1 || scene.meshInstances[0].worldFromObject != glm::dmat4(1.0))
      throw std::runtime_error("the minimal shader takes one mesh instance without a transform");
    std::ifstream in(shaderPath);
    std::stringstream text;
    text << in.rdbuf();
    CompiledShader shader = compileShader({"minimal_mesh.comp", {}, "", text.str()});
    BindingSpec bindings[] = {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                              {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                              {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                              {3, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER},
                              {4, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER},
                              {5, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER}};
    program_ = std::make_unique<ComputeProgram>(ctx, shader.spirv, bindings, 0, std::span<const uint32_t>{}, "minimal mesh");
    PackedMeshes meshes = packMeshes(scene);
    CameraBasis cam = cameraBasis(scene.camera);
    double aspect = double(width_) / height_;
    const LightDesc& light = scene.lights.at(0);
    const MaterialDesc& m = scene.materials[scene.meshInstances[0].material.value_or(0)];
    Params params{};
    uint32_t root = meshes.roots[0];
    float rootBits;
    std::memcpy(&rootBits, &root, 4);
    set4(params.eye, scene.camera.position);
    params.eye[3] = rootBits;
    set4(params.right, cam.right * cam.tanHalfFov * aspect);
    set4(params.up, cam.up * cam.tanHalfFov);
    set4(params.forward, cam.forward);
    set4(params.toLight, glm::normalize(-light.direction));
    set4(params.color, m.color, m.ka);
    set4(params.light, light.intensity, m.kd);
    set4(params.ambient, scene.ambient);
    set4(params.background, scene.background);
    params.size[0] = width_;
    params.size[1] = height_;
    auto upload = [&](const Bytes& bytes, const char* name) {
      Buffer b(ctx, bytes.size(), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
               MemoryUse::Upload, name);
      b.write(bytes.data(), bytes.size());
      return b;
    };
    nodes_ = upload(meshes.nodes, "minimal nodes");
    triangles_ = upload(meshes.triangles, "minimal triangles");
    pixels_ = Buffer(ctx, size_t(width_) * height_ * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Readback, "pixels");
    params_ = Buffer(ctx, sizeof(params), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload, "params");
    params_.write(&params, sizeof(params));
    program_->bindBuffer(0, pixels_.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    program_->bindBuffer(1, nodes_.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    program_->bindBuffer(2, triangles_.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    program_->bindBuffer(3, params_.handle(), VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
    nodeTexels_ = BufferView(ctx, nodes_, VK_FORMAT_R32G32B32A32_SFLOAT, 0, VK_WHOLE_SIZE, "minimal node texels");
    triangleTexels_ = BufferView(ctx, triangles_, VK_FORMAT_R32G32B32A32_SFLOAT, 0, VK_WHOLE_SIZE, "minimal triangle texels");
    program_->bindTexelBuffer(4, nodeTexels_.handle(), VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER);
    program_->bindTexelBuffer(5, triangleTexels_.handle(), VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER);
    timestamps_ = TimestampPool(ctx, 2);
  }

  double render() { return bench::timedDispatch(ctx_, *program_, timestamps_, width_, height_); }

  RenderedImage image() {
    pixels_.invalidate();
    const float* rgba = static_cast<const float*>(pixels_.mapped());
    RenderedImage out{width_, height_, std::vector<float>(size_t(width_) * height_ * 3), {}};
    for (size_t i = 0; i < size_t(width_) * height_; ++i)
      for (int c = 0; c < 3; ++c) out.rgb[i * 3 + c] = rgba[i * 4 + c];
    return out;
  }

 private:
  const Context& ctx_;
  uint32_t width_, height_;
  std::unique_ptr<ComputeProgram> program_;
  Buffer nodes_, triangles_, pixels_, params_;
  BufferView nodeTexels_, triangleTexels_;
  TimestampPool timestamps_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"the engine's mesh path against a minimal one-file shader"};
  uint32_t frames = 7;
  std::string scenePath = VKMARCH_SOURCE_DIR "/scenes/bench_mesh.json";
  app.add_option("--frames", frames, "interleaved frames of each");
  std::vector<std::string> shaderPaths;
  app.add_option("--scene", scenePath, "one untransformed mesh instance and a directional light");
  app.add_option("--shader", shaderPaths,
                 "minimal shaders to time, interleaved (default: the three in tests/bench)");
  std::vector<std::string> engineShaderDirs;
  app.add_option("--engine-shaders", engineShaderDirs, "also time the engine compiled from this compute/ folder");
  bool noMinimal = false;
  app.add_flag("--no-minimal", noMinimal, "time no minimal shader (unless --shader names some)");
  std::string imagePath;
  app.add_option("--image", imagePath, "write the last minimal shader's last frame here");
  CLI11_PARSE(app, argc, argv);
  try {
    SceneDesc scene = loadScene(scenePath);
    Context ctx;
    RenderSettings settings;
    settings.meshBackend = MeshBackend::Bvh;
    // The engine as built, then compiled from each --engine-shaders folder (VKMARCH_SHADER_DIR).
    std::vector<std::unique_ptr<Renderer>> engines;
    engines.push_back(std::make_unique<Renderer>(ctx, scene, settings));
    for (const std::string& dir : engineShaderDirs) {
      setenv("VKMARCH_SHADER_DIR", dir.c_str(), 1);
      engines.push_back(std::make_unique<Renderer>(ctx, scene, settings));
      unsetenv("VKMARCH_SHADER_DIR");
    }
    if (shaderPaths.empty() && !noMinimal)
      for (const char* name : {"minimal_mesh.comp", "minimal_mesh_texels.comp", "minimal_mesh_packet.comp"})
        shaderPaths.push_back(std::string(VKMARCH_SOURCE_DIR "/tests/bench/") + name);
    std::vector<std::unique_ptr<MinimalMesh>> minimal;
    for (const std::string& path : shaderPaths) minimal.push_back(std::make_unique<MinimalMesh>(ctx, scene, path));
    FrameStats stats;
    for (auto& engine : engines) engine->render(&stats);
    for (auto& m : minimal) m->render();
    std::vector<std::vector<double>> e(engines.size()), m(minimal.size());
    for (uint32_t i = 0; i < frames; ++i) {
      for (size_t k = 0; k < engines.size(); ++k) {
        engines[k]->render(&stats);
        e[k].push_back(stats.dispatchGpuMs);
      }
      for (size_t k = 0; k < minimal.size(); ++k) m[k].push_back(minimal[k]->render());
    }
    std::printf("engine  dispatch ms median %7.2f  min %7.2f\n", median(e[0]), minimum(e[0]));
    for (size_t k = 1; k < engines.size(); ++k)
      std::printf("engine  dispatch ms median %7.2f  min %7.2f  ratio to the first %.3f (medians)  shaders from %s\n",
                  median(e[k]), minimum(e[k]), median(e[k]) / median(e[0]), engineShaderDirs[k - 1].c_str());
    for (size_t k = 0; k < minimal.size(); ++k)
      std::printf("minimal dispatch ms median %7.2f  min %7.2f  ratio engine / minimal %.3f (medians)  %s\n",
                  median(m[k]), minimum(m[k]), median(e[0]) / median(m[k]), shaderPaths[k].c_str());
    if (!imagePath.empty() && !minimal.empty()) writeImage(imagePath, minimal.back()->image());
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_mesh_minimal: %s\n", ex.what());
    return 1;
  }
  return 0;
}
