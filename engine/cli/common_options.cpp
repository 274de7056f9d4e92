#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "cache/disk_cache.h"
#include "cli/device_option.h"
#include "cli/number_checks.h"
#include "core/cpu_vector_width.h"
#include "core/error.h"
#include "core/threads.h"
#include "io/progress.h"
#include "scene/scene_bounds.h"
#include "scene/quality_preset.h"
#include "vulkan/driver_filter.h"

#include "cli/commands.h"
#include "shared/constants.h"

namespace vkm::cli {

void CacheOptions::add(CLI::App& app) {
  app.add_option("--cache-dir", folder,
                 "where compiled shaders and pipelines persist (default $VKMARCH_CACHE_DIR, $XDG_CACHE_HOME/vkmarch "
                 "or ~/.cache/vkmarch); Mesa's shader cache goes to DIR/mesa unless MESA_SHADER_CACHE_DIR is set");
  app.add_flag("--no-cache", disabled, "no persistent caches: neither vkmarch's nor Mesa's shader cache");
}

std::filesystem::path CacheOptions::resolvedFolder() const {
  if (disabled) return {};
  return folder.empty() ? defaultCacheFolder() : std::filesystem::path(folder);
}

void CacheOptions::apply() const {
  configureProcessCache(resolvedFolder());
  if (disabled) {
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    return;
  }
  if (folder.empty()) return;  // Mesa's own default folder
  if (!std::getenv("MESA_SHADER_CACHE_DIR"))
    setenv("MESA_SHADER_CACHE_DIR", (std::filesystem::path(folder) / "mesa").c_str(), 1);
}

void addSetOption(CLI::App& app, std::vector<std::string>& sets) {
  app.add_option("--set", sets,
                 "POINTER=VALUE: set a scene field before the scene is read, by its JSON pointer (repeatable): "
                 "--set /camera/fov=30 --set /objects/0/radius=2 --set /lights/0/intensity=[1,0.9,0.8]; a value "
                 "that is not JSON is a string (--set /objects/1/material=glass)")
      ->allow_extra_args(false);
}

void addThreadsOption(CLI::App& app, uint32_t& threads) {
  app.add_option("--threads", threads,
                 "threads for the whole process: lavapipe's (it reads LP_NUM_THREADS, which this sets) and the "
                 "host's (BVH builds, readback, image writers); default LP_NUM_THREADS, else the cores; a GPU is "
                 "not affected")
      ->check(CLI::Range(1u, 1024u));
}

void CommonOptions::add(CLI::App& app) {
  cache.add(app);
  addSetOption(app, sets);
  addThreadsOption(app, threads);
  app.add_flag("-q,--quiet", quiet, "print only errors and warnings: no progress bar, no report lines");
  app.add_flag("--frame", frame,
               "move the camera along its view direction to look at the whole scene (its objects' bounds; planes "
               "are unbounded), keeping its up and field of view");
  addSamplingOptions(app);
  addShaderOptions(app);
  addImageOptions(app);
  addSdfOptions(app);
  addMeshOptions(app);
  app.add_option("--precision", precision, "shader arithmetic: float (default), or double (the reference)")
      ->check(CLI::IsMember({"float", "double"}));
  app.add_option("--quality", quality,
                 "knob preset: draft, preview, final (the scene's own settings) or reference (double, 256 spp, "
                 "depth 15, every ray, a seed of its own); explicit knobs apply after it")
      ->check(CLI::IsMember({"draft", "preview", "final", "reference"}));
}

// Light culling, seeds, the sample pattern and adaptive antialiasing.
void CommonOptions::addSamplingOptions(CLI::App& app) {
  app.add_option("--light-cutoff", lightCutoff,
                 "light culling: a point, spot or Warn light sample weaker than this (attenuated, max rgb) is "
                 "skipped with its shadow ray (0: never)")
      ->check(nonNegativeNumber());
  app.add_option("--seed", seed, "sample-sequence seed: renders with different seeds share no sample positions");
  app.add_option("--sampler", sampler,
                 "sample pattern in a pixel: stratified (jittered grid), regular (grid centres, as POV-Ray), sobol "
                 "(scrambled low-discrepancy sequence, any count)")
      ->check(CLI::IsMember({"stratified", "regular", "sobol"}));
  app.add_option("--aa-threshold", aaThreshold,
                 "adaptive antialiasing: pixels differing from a neighbour by more than this (rgb, display range) get "
                 "--aa-samples more samples (0: off)")
      ->check(finiteRange(0.0, 1.0));
  app.add_option("--aa-samples", aaSamples, "adaptive antialiasing: extra samples of a refined pixel")
      ->check(CLI::Range(1u, 65536u));
}

// Which shader is built: specialized or über, knobs as constants or run-time values.
void CommonOptions::addShaderOptions(CLI::App& app) {
  app.add_option("--shader", shader,
                 "specialized (only what the scene uses: fastest frames) or uber (every analytic, light and material "
                 "feature, counts at run time: one pipeline for all such scenes, one JIT)")
      ->check(CLI::IsMember({"specialized", "uber"}))
      ->capture_default_str();
  app.add_option("--cpu-vector-width", cpuVectorWidth,
                 "lavapipe's SIMD width (LP_NATIVE_VECTOR_WIDTH): 128 halves its shader JIT and makes frames 0.8-2.1x "
                 "as long (same pixels); auto: 128 for a one-frame render of at most 4M pixel samples (width x "
                 "height x spp) on lavapipe (--device cpu, or auto on a machine without GPU device nodes) unless "
                 "LP_NATIVE_VECTOR_WIDTH is set, else native. Each width keeps its own Mesa shader cache. A GPU is "
                 "not affected")
      ->check(CLI::IsMember({"auto", "native", "128"}))
      ->capture_default_str();
  app.add_flag("--constant-knobs", constantKnobs,
               "compile spp, max depth and SDF steps in as specialization constants (each value a new pipeline; "
               "for measuring what run-time knobs cost)");
}

// The device, the image's size and samples, tiles, Warn lights and secondary rays.
void CommonOptions::addImageOptions(CLI::App& app) {
  addDeviceOption(app, device, "auto (prefer a GPU), cpu (lavapipe), or a device index from `vkmarch devices`");
  app.add_option("--width", width, "image width in pixels (overrides the scene)")->check(CLI::Range(1u, 32768u));
  app.add_option("--height", height, "image height in pixels (overrides the scene)")->check(CLI::Range(1u, 32768u));
  app.add_option("--spp", spp, "stratified samples per pixel (overrides the scene)")->check(CLI::Range(1u, 65536u));
  app.add_option("--tile", tile, "tile edge in pixels: the image is dispatched tile by tile")
      ->check(CLI::Range(8u, 32768u))
      ->capture_default_str();
  app.add_option("--warn-grid", warnGrid, "N: every Warn light becomes an N x N grid of point sources")
      ->check(CLI::Range(1u, 64u));
  app.add_option("--warn-samples", warnSamples,
                 "K: each camera sample shadow-tests K stratified points of a Warn grid (0: all)")
      ->check(CLI::Range(0, 4096));
  app.add_option("--max-depth", maxDepth, "secondary bounces per camera ray (reflection, refraction)")
      ->check(CLI::Range(0, VKM_RAY_STACK_SIZE - 1));
  app.add_option("--min-contribution", minContribution, "secondary rays weighing less are not traced")
      ->check(finiteRange(0.0, 1.0));
}

// Sphere tracing.
void CommonOptions::addSdfOptions(CLI::App& app) {
  app.add_option("--sdf-max-steps", sdfMaxSteps, "sphere-tracing steps per ray and SDF object")
      ->check(CLI::Range(1u, 1u << 20));
  app.add_option("--sdf-threshold", sdfThreshold, "SDF hit threshold relative to the distance t (pixel footprint)")
      ->check(positiveNumber());
  app.add_option("--sdf-threshold-absolute", sdfThresholdAbsolute, "SDF hit threshold floor in world units")
      ->check(nonNegativeNumber());
  app.add_option("--sdf-max-distance", sdfMaxDistance, "sphere tracing stops this far along a ray")
      ->check(positiveNumber());
  app.add_option("--sdf-relaxation", sdfRelaxation, "over-relaxation omega of enhanced sphere tracing, [1, 2) (1: plain)")
      ->check(finiteRange(1.0, 1.999));
  app.add_option("--sdf-normals", sdfNormals, "SDF normals: tetrahedron (4 evaluations) or central (6)")
      ->check(CLI::IsMember({"tetrahedron", "central"}));
  app.add_option("--sdf-bounds", sdfBounds, "march only inside each SDF object's bounding sphere: on or off")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--penumbra", penumbra, "K: every light casts soft SDF shadows with penumbra factor K (0: hard)")
      ->check(nonNegativeNumber());
}

// Mesh traversal and BVH builds.
void CommonOptions::addMeshOptions(CLI::App& app) {
  app.add_option("--mesh-backend", meshBackend,
                 "mesh traversal: bvh (the project's), rayquery (the driver's acceleration structures), auto")
      ->check(CLI::IsMember({"auto", "bvh", "rayquery"}))
      ->capture_default_str();
  app.add_option("--mesh-fetch", meshFetch,
                 "how the bvh backend reads nodes and triangles: texels (texel buffers), addresses (device "
                 "addresses, no size limit), auto (texels where they fit)")
      ->check(CLI::IsMember({"auto", "texels", "addresses"}))
      ->capture_default_str();
  app.add_option("--mesh-packets", meshPackets,
                 "trace meshes in packets of 8 x 4 rays where scene and device allow (on), or ray by ray (off); "
                 "auto: on, except that a one-frame render takes packets only when their shader is cached")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--bvh-quality", bvhQuality, "mesh BVH build: fast (Morton order), balanced or high (binned SAH: slower build, cheaper tree)")
      ->check(CLI::IsMember({"fast", "balanced", "high"}));
  app.add_option("--bvh-width", bvhWidth,
                 "children a mesh BVH node: 2 (binary nodes) or 4 (wide nodes, boxes quantised to 8 bits)")
      ->check(CLI::IsMember({2u, 4u}));
}

ContextOptions CommonOptions::contextOptions(uint64_t oneFramePixelSamples) const {
  // auto: only where the device will be lavapipe (the width is read when the first Vulkan
  // instance lists its devices, so the choice comes before any).
  bool cpuDevice = device.kind == DeviceChoice::Kind::Cpu ||
                   (device.kind == DeviceChoice::Kind::Auto && !gpuDeviceNodesPresent());
  bool narrow = cpuVectorWidth == "128" ||
                (cpuVectorWidth == "auto" && cpuDevice && oneFramePixelSamples > 0 &&
                 oneFramePixelSamples <= kNarrowJitMaxPixelSamples && !std::getenv("LP_NATIVE_VECTOR_WIDTH"));
  // Before the cache options, which give Mesa's cache DIR/mesa only where it has no folder yet.
  setCpuVectorWidth(narrow && narrowerThanNative() ? kNarrowVectorBits : 0, cache.resolvedFolder());
  // The device will be a CPU one: the loader need not open the GPU drivers (vulkan/driver_filter.h).
  if (cpuDevice) openOnlyCpuDrivers();
  cache.apply();
  setThreadCount(threads);
  ContextOptions options;
  options.device = device;
  options.validation = validationFromEnvironment();
  return options;
}

RenderSettings CommonOptions::renderSettings() const {
  RenderSettings settings;
  settings.width = width;
  settings.height = height;
  settings.samplesPerPixel = spp;
  settings.precision = precisionValue();
  settings.tileSize = tile;
  settings.progress = Progress::bar("render", !quiet);
  settings.constantKnobs = constantKnobs;
  settings.uberShader = shader == "uber";
  settings.meshBackend = meshBackend == "bvh" ? MeshBackend::Bvh : meshBackend == "rayquery" ? MeshBackend::RayQuery : MeshBackend::Auto;
  settings.meshPackets = meshPackets != "off";
  settings.meshFetch = meshFetch == "texels" ? MeshFetch::Texels : meshFetch == "addresses" ? MeshFetch::Addresses : MeshFetch::Auto;
  return settings;
}

Precision CommonOptions::precisionValue() const {
  if (!precision.empty()) return precision == "double" ? Precision::Double : Precision::Float;
  return quality == "reference" ? Precision::Double : Precision::Float;
}

void CommonOptions::applyTo(SceneDesc& scene) const {
  if (!quality.empty()) applyQualityPreset(scene, *parseQualityPreset(quality));
  if (frame)
    scene.camera = framedCamera(scene.camera, sceneBounds(scene),
                                double(width ? width : scene.width) / double(height ? height : scene.height));
  for (LightDesc& l : scene.lights)
    if (l.kind == LightKind::Warn) {
      if (warnGrid) l.grid = {warnGrid, warnGrid};
      if (warnSamples >= 0) l.samples = static_cast<uint32_t>(warnSamples);
    }
  if (maxDepth >= 0) scene.quality.maxDepth = static_cast<uint32_t>(maxDepth);
  if (minContribution >= 0) scene.quality.minContribution = minContribution;
  QualityDesc& q = scene.quality;
  if (sdfMaxSteps) q.sdfMaxSteps = *sdfMaxSteps;
  if (sdfThreshold) q.sdfThreshold = *sdfThreshold;
  if (sdfThresholdAbsolute) q.sdfThresholdAbsolute = *sdfThresholdAbsolute;
  if (sdfMaxDistance) q.sdfMaxDistance = *sdfMaxDistance;
  if (sdfRelaxation) q.sdfRelaxation = *sdfRelaxation;
  if (!sdfNormals.empty()) q.sdfNormals = sdfNormals == "central" ? SdfNormals::Central : SdfNormals::Tetrahedron;
  if (!sdfBounds.empty()) q.sdfBounds = sdfBounds == "on";
  if (penumbra)
    for (LightDesc& l : scene.lights) l.penumbra = *penumbra;
  if (lightCutoff) q.lightCutoff = *lightCutoff;
  if (seed) q.seed = *seed;
  if (aaThreshold) q.aaThreshold = *aaThreshold;
  if (aaSamples) q.aaSamples = *aaSamples;
  if (!sampler.empty())
    q.sampler = sampler == "sobol" ? SamplerKind::Sobol : sampler == "regular" ? SamplerKind::Regular : SamplerKind::Stratified;
  if (!bvhQuality.empty())
    q.bvhQuality = bvhQuality == "fast" ? BvhQuality::Fast : bvhQuality == "high" ? BvhQuality::High : BvhQuality::Balanced;
  if (bvhWidth) q.bvhWidth = *bvhWidth;
}

int validationExitCode(uint64_t messages) {
  if (validationFromEnvironment() != Validation::Fatal || messages == 0) return 0;
  std::fprintf(stderr, "vkmarch: %llu validation message(s) (VKMARCH_VALIDATION=fatal)\n",
               static_cast<unsigned long long>(messages));
  return exitStatus(ErrorKind::Validation);
}

int validationExitCode(const Context& ctx) { return validationExitCode(ctx.validationMessages()); }

}  // namespace vkm::cli
