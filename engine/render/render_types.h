#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/image.h"
#include "scene/features.h"
#include "vulkan/upload_batch.h"

namespace vkm {

enum class MeshBackend { Auto, Bvh, RayQuery };
// How the BVH backend reads nodes and triangles: uniform texel buffers (texelFetch; on lavapipe
// 1.3x faster than device addresses, whose per-lane loads do not vectorise) or device addresses
// (no size limit but memory); auto: texels when they fit in maxTexelBufferElements.
enum class MeshFetch { Auto, Texels, Addresses };

// Pixel samples in one frame past which a cold packet shader's JIT pays (RenderSettings::
// packetsOnlyWhenCached; the measurement is in renderer.cpp).
inline constexpr uint64_t kColdPacketsPayOffSamples = 25'000'000;

struct RenderSettings {
  uint32_t width = 0, height = 0;   // 0: the scene's
  uint32_t samplesPerPixel = 0;     // 0: the scene's
  Precision precision = Precision::Float;
  uint32_t tileSize = 256;          // pixels per tile edge (256 measured fastest on lavapipe)
  double submitBudgetMs = 100;      // aim for submissions about this long
  // Told how far each render() has got: pixel samples done of the total and a note ("sample 2/4"),
  // and once more with done == total at the end. Empty: nothing is reported (the CLI draws a
  // terminal bar with it: io/progress.h progressBar).
  std::function<void(uint64_t done, uint64_t total, const std::string& note)> progress;
  // Multi-view: this many views of width x height, each with its own camera, rendered as tiles of
  // one image in one frame (renderViews); 1 renders one view.
  uint32_t views = 1;
  // Count sphere-tracing steps per pixel (FrameStats::sdf, RenderedImage::sdfSteps): a shader
  // variant of its own, so renders without it pay nothing.
  bool sdfStats = false;
  // Auxiliary outputs per pixel (RenderedImage::aovs): what camera rays meet, and the coverage. A
  // shader variant of its own (mesh packets too, where the scene takes them).
  bool aovs = false;
  // Camera rays that miss add nothing to the colour (with aovs: an alpha channel, premultiplied).
  bool transparentBackground = false;
  // Render only pixels [x0, x1) x [y0, y1) of the frame and return that region (render(),
  // renderSamples()); x1 = 0: the whole frame. Its pixels equal the whole frame's.
  struct Crop {
    uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool active() const { return x1 > 0; }
  } crop;
  // How meshes are traversed: the project's BVH, the driver's acceleration structures through
  // ray queries, or auto (ray queries on GPUs that have them, the BVH on CPU devices: measured
  // faster on lavapipe).
  MeshBackend meshBackend = MeshBackend::Auto;
  MeshFetch meshFetch = MeshFetch::Auto;
  // How mesh arrays reach device memory: written in place on CPU and integrated devices,
  // through staging buffers on discrete GPUs (UploadBatch); tests force either.
  UploadPath meshUploads = UploadPath::Auto;
  // Trace the mesh in packets (a subgroup's 8 lanes, kPacketRays rays each) where the scene and
  // device allow (packetsFit and an 8-lane subgroup with ballot and shuffle: lavapipe), about 2x
  // faster there; false: ray by ray.
  bool meshPackets = true;
  // One frame to render (a single `render`): packets only where the packet shader is in the
  // caches or the frame has kColdPacketsPayOffSamples pixel samples or more. Cold, its JIT costs
  // seconds on lavapipe, more than packets save on one frame (scenes/mesh.json at 640x360, empty
  // caches: 10.4 s to the image, 3.9 s ray by ray).
  bool packetsOnlyWhenCached = false;
  // Samples per pixel, max depth and SDF step limit as specialization constants (each new value a
  // new pipeline and JIT) instead of run-time header values; kept to measure what each costs.
  bool constantKnobs = false;
  // The über shader (uberFeatures): every analytic, light and material feature compiled in and
  // counts read at run time, so scenes share one pipeline; slower frames, one JIT for all.
  bool uberShader = false;
  // The refinement pass of adaptive antialiasing (internal): shades a list of pixels.
  bool refineList = false;
  // Per-pixel outputs through device addresses even when bindings would do (tests compare both
  // ways); images past maxStorageBufferRange always use them.
  bool outputAddresses = false;
  // Force the driver's lazy JIT at set-up with a one-workgroup dispatch (SetupStats::jitMs), so
  // frame timings never include it.
  bool warmUp = true;
};

// Sphere-tracing cost of a frame (RenderSettings::sdfStats).
struct SdfStats {
  uint64_t steps = 0;          // distance evaluations of every march (camera, shadow, secondary rays)
  uint64_t marches = 0;        // marches of one ray through one object's bound
  uint64_t stepLimitHits = 0;  // marches that ended at the step limit
  uint32_t maxSteps = 0;       // the most steps of one march
  double meanSteps() const { return marches ? double(steps) / double(marches) : 0.0; }
};

struct FrameStats {
  double dispatchGpuMs = 0;   // GPU timestamps around the dispatches, summed over submissions
  double dispatchWallMs = 0;  // host time from the first submit to the last dispatch's fence
  double readbackMs = 0;      // copy to host and conversion
  double frameMs = 0;         // whole frame: record, submit, dispatch, readback
  uint64_t primaryRays = 0;
  uint64_t secondaryRays = 0;  // shadow, reflected and refracted rays
  uint64_t tracedRays = 0;     // every ray the shader counted
  uint64_t nonFiniteSamples = 0;  // NaN samples, written as 0 (a defect)
  uint64_t clampedSamples = 0;    // samples or pixel sums past float's range, clamped to its largest value
  uint64_t sdfOvershoots = 0;     // SDF steps that crossed a surface unrelaxed: a step_scale too large
  uint64_t refinedPixels = 0;  // adaptive antialiasing: pixels that got the extra samples
  uint32_t dispatches = 0;
  uint32_t submissions = 0;
  SdfStats sdf;
  uint64_t rays() const { return primaryRays + secondaryRays; }
};

struct SetupStats {
  double compileMs = 0;      // GLSL -> SPIR-V (0 when cached)
  std::string spirvSource;   // "compiled", "memory" or "disk"
  double pipelineMs = 0;     // vkCreateComputePipelines and layouts
  // The driver's JIT: the first dispatch of the new pipeline (one workgroup) minus the same
  // dispatch once warm. llvmpipe compiles at the first dispatch; GPU drivers at pipeline creation.
  double jitMs = 0;
  double uploadMs = 0;       // scene buffers
  std::string features;      // ShaderPlan::describe()
  // Meshes (when the scene has some).
  uint64_t meshTriangles = 0, meshInstances = 0, meshNodes = 0;
  double bvhBuildMs = 0;      // the project's bottom-level BVHs, on the CPU (or loaded from the disk cache)
  uint32_t bvhsCached = 0;    // bottom levels loaded from the disk cache, not built
  double accelBuildMs = 0;    // the driver's acceleration structures (ray-query backend)
  double meshWriteMs = 0;     // the mesh arrays written into device memory (staged and copied on GPUs)
  uint64_t meshGpuBytes = 0;  // device memory of the mesh data
  std::string meshBackend;    // "bvh" or "rayquery"
  std::string meshFetch;      // the BVH backend's reads: "texels" or "addresses" (empty for rayquery)
  bool meshPackets = false;   // the mesh traced in packets (render_packets.comp)
  uint32_t meshBvhWidth = 0;  // children a bottom-level node: 2 or 4 (0 for rayquery)
  bool meshPacketsSkippedCold = false;  // packets fit but their shader was cold (packetsOnlyWhenCached)
};

}  // namespace vkm
