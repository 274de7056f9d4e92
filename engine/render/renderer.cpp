#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <future>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "core/error.h"
#include "core/warning.h"
#include "core/threads.h"
#include "core/timer.h"
#include "gpu/gpu_scene.h"
#include "gpu/layout.h"
#include "render/accumulator_conversion.h"
#include "render/dispatch_plan.h"
#include "render/scene_buffers.h"
#include "render/texture_set.h"
#include "scene/camera_relative.h"
#include "scene/features.h"
#include "scene/placement.h"
#include "shader/compiler.h"
#include "vulkan/check.h"
#include "vulkan/compute_program.h"
#include "vulkan/context.h"
#include "vulkan/resources.h"

namespace vkm {
namespace {

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags srcAccess, VkPipelineStageFlags dst,
                   VkAccessFlags dstAccess) {
  VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  b.srcAccessMask = srcAccess;
  b.dstAccessMask = dstAccess;
  vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &b, 0, nullptr, 0, nullptr);
}

}  // namespace

struct Renderer::Impl {
  const Context& ctx;
  std::vector<float> spareRgb;  // a frame's colour memory handed back by recycle()
  double lastDispatchMs = 0;    // the last submission's wall time a dispatch (first batch of the next frame)
  SceneDesc scene;
  RenderSettings settings;
  FrameSetup frame;
  SetupStats setup;
  DispatchPlan plan;
  uint32_t cpuThreads = cpuDriverThreads();  // how a CPU driver splits a dispatch (blockGrid)
  std::unique_ptr<SceneBuffers> sceneBuffers;
  Buffer counters, accumulator, readback;  // readback only where the accumulator is not host-visible
  Buffer views;                            // multi-view cameras
  Buffer sdfStats;                         // per-pixel sphere-tracing counts (settings.sdfStats)
  Buffer aovs;                             // per-pixel auxiliary outputs (settings.aovs)
  std::vector<std::string> idNames;        // with aovs: the JSON pointer of each object id
  std::vector<uint32_t> idOfPrimitive;     // the shader's primitive index -> object id
  Buffer refineList;                       // the refinement pass's pixels (settings.refineList)
  std::unique_ptr<Renderer> refiner;       // adaptive antialiasing: the refinement pass
  uint64_t perSampleLoops = 0, loopCap = 0;  // the plan's inputs (refinement passes plan again)
  TimestampPool timestamps;
  std::unique_ptr<ComputeProgram> program;
  ShaderPlan features;
  std::vector<uint32_t> specialization;
  std::vector<TextureKey> textureKeys;
  size_t lastUploadBytes = 0;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;

  // Camera-relative rendering: the scene goes to the GPU with this world point (renderOrigin of
  // the camera) at coordinate 0, so float keeps its precision near the camera wherever the scene
  // lies; update() moves it with the camera, and the shader's code (SDF trees) never depends on it.
  glm::dvec3 origin;

  Impl(const Context& c, const SceneDesc& s, const RenderSettings& r)
      : ctx(c), scene(s), settings(r), origin(renderOrigin(s.camera.position)) {}

  ~Impl() {
    if (fence) vkDestroyFence(ctx.device(), fence, nullptr);
    if (cmd) vkFreeCommandBuffers(ctx.device(), ctx.commandPool(), 1, &cmd);
  }

  bool useRayQuery() const {
    if (scene.meshInstances.empty()) return false;
    switch (settings.meshBackend) {
      case MeshBackend::Bvh: return false;
      case MeshBackend::RayQuery:
        if (!ctx.info().rayQuery)
          fail(ErrorKind::Device, "the ray-query mesh backend needs VK_KHR_ray_query and VK_KHR_acceleration_structure, which " +
                                      ctx.info().name + " lacks");
        return true;
      default: return autoPrefersRayQuery(ctx.info());
    }
  }

  void checkLimits() const {
    const DeviceInfo& info = ctx.info();
    uint32_t limit = info.maxImageDimension2D;
    if (frame.width > limit || frame.height > limit)
      fail(ErrorKind::Device, scene.file + ": image " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                                  " exceeds the device's limit of " + std::to_string(limit) + " pixels per side (" +
                                  info.name + ")");
    if (settings.precision == Precision::Double && !info.shaderFloat64)
      fail(ErrorKind::Device, "double precision needs shaderFloat64, which " + info.name + " lacks");
    if (settings.precision == Precision::Float) {
      FloatRange range = checkFloatRange(scene);
      if (!range.error.empty()) fail(ErrorKind::Input, range.error);
      if (!range.warning.empty()) warn(range.warning);
    }
    // The per-pixel buffers (16 bytes a pixel): past maxStorageBufferRange they are reached by
    // device address (outputAddresses), and no buffer may exceed one allocation.
    uint64_t bytes = accumulatorBytes();
    auto mib = [](uint64_t b) { return std::to_string((b + (1u << 20) - 1) >> 20) + " MiB"; };
    std::string image = std::to_string(frame.width) + "x" + std::to_string(frame.height);
    if (info.maxMemoryAllocationSize && bytes > info.maxMemoryAllocationSize)
      fail(ErrorKind::Device, scene.file + ": image " + image + " needs a " + mib(bytes) + " accumulator, more than " +
                                  info.name + " allocates at once (" + mib(info.maxMemoryAllocationSize) + ")");
    if (settings.aovs && info.maxMemoryAllocationSize && aovBytes() > info.maxMemoryAllocationSize)
      fail(ErrorKind::Device, scene.file + ": image " + image + " needs " + mib(aovBytes()) +
                                  " for its auxiliary outputs (AOVs and alpha), more than " + info.name +
                                  " allocates at once (" + mib(info.maxMemoryAllocationSize) + ")");
    if (std::max(bytes, settings.aovs ? aovBytes() : 0) > info.maxStorageBufferRange && !info.bufferDeviceAddress)
      fail(ErrorKind::Device, scene.file + ": image " + image + " needs a " + mib(bytes) + " accumulator; " + info.name +
                                  " binds at most " + mib(info.maxStorageBufferRange) +
                                  " (maxStorageBufferRange) and has no bufferDeviceAddress to reach more");
  }

  // The accumulator's size; the SDF step counts take as much, the refinement list a quarter.
  uint64_t accumulatorBytes() const { return uint64_t(frame.width) * frame.height * 4 * sizeof(float); }
  uint64_t aovBytes() const { return 3 * accumulatorBytes(); }  // three vec4 a pixel (scene/aov.glsl)

  // Compiles the render shader (or takes it from the caches) and creates its pipeline; checks its
  // workgroup against the dispatch grid.
  void makeProgram() {
    CompiledShader shader = compileShader(
        {features.meshPackets ? "render_packets.comp" : "render.comp", features.defines(), features.sdfCode});
    setup.compileMs = shader.compileMs;
    setup.spirvSource = shaderOriginName(shader.origin);
    Stopwatch pipelineWatch;
    std::vector<BindingSpec> bindings = renderBindings(features);
    program = std::make_unique<ComputeProgram>(ctx, shader.spirv, bindings,
                                               static_cast<uint32_t>(sizeof(gpu::LayoutF::DispatchParams)),
                                               specialization, "render");
    // The dispatch grid (blockGrid) counts 8 x 8 pixel blocks, one a workgroup: the packet shader's
    // invocations shade a column of VKM_PACKET_RAYS pixels each.
    std::array<uint32_t, 3> workgroup = program->interface().workgroupSize;
    uint32_t pixelsPerInvocation = features.meshPackets ? kPacketRays : 1u;
    if (workgroup[0] != VKM_WORKGROUP_X || workgroup[1] * pixelsPerInvocation != VKM_WORKGROUP_Y || workgroup[2] != 1)
      fail(ErrorKind::Internal, "render: the shader's workgroup is " + std::to_string(workgroup[0]) + " x " +
                                    std::to_string(workgroup[1]) + " x " + std::to_string(workgroup[2]) +
                                    " invocations; the dispatch grid is of " + std::to_string(VKM_WORKGROUP_X) + " x " +
                                    std::to_string(VKM_WORKGROUP_Y) + " pixel blocks");
    setup.pipelineMs = pipelineWatch.ms();
  }

  // The dispatch plan: tiles, samples a pass under the driver's loop cap, the crop, refinement.
  void planFrame(const PlacedScene& placed) {
    // Plan: an upper bound of the loop iterations one sample costs (primitive loops for the camera
    // ray and each shadow ray, the light loop, the box slab loop, pow's series in double).
    uint64_t prims = placed.primitives.size();
    uint64_t lights = scene.lights.size();
    uint64_t perSample = (prims * 3 + 1) * (1 + lights) + lights * 48 + 16;
    perSample += uint64_t(scene.sdfObjects.size()) * scene.quality.sdfMaxSteps * (1 + lights);
    perSample += uint64_t(scene.meshInstances.size()) * 512 * (1 + lights);  // BVH nodes and triangles a ray visits
    uint64_t cap = driverLoopIterationCap(ctx.info().driverId, ctx.info().driverInfo);
    perSampleLoops = perSample;
    loopCap = cap;
    plan = planDispatches(
        {frame.width, frame.height, frame.samplesPerPixel, settings.tileSize, perSample, cap, samplesPerPass()});
    if (settings.crop.active()) plan.dispatches = cropDispatches(plan.dispatches);
    // A refinement pass's grid (VKM_REFINE_ROW wide, every pixel at most) sizes its counters.
    if (settings.refineList) plan = refinePlan(uint32_t(std::min<uint64_t>(uint64_t(frame.width) * frame.height, 1u << 31)));
    if (cap && plan.passes > 1)
      warn(ctx.info().driverInfo + " ends shader loops after " + std::to_string(cap) + " iterations; rendering " +
           std::to_string(plan.samplesPerPass) + " sample(s) per pass in " + std::to_string(plan.passes) + " passes");
  }

  void recordMeshStats() {
    if (const MeshStats* m = sceneBuffers->meshStats()) {
      setup.meshTriangles = m->triangles;
      setup.meshInstances = m->instances;
      setup.meshNodes = m->nodes;
      setup.bvhBuildMs = m->buildMs;
      setup.bvhsCached = m->cachedBvhs;
      setup.accelBuildMs = m->accelBuildMs;
      setup.meshWriteMs = m->writeMs;
      setup.meshGpuBytes = m->gpuBytes;
      setup.meshBackend = features.meshRayQuery ? "rayquery" : "bvh";
      setup.meshFetch = features.meshRayQuery ? "" : features.meshTexels ? "texels" : "addresses";
      setup.meshPackets = features.meshPackets;
      setup.meshBvhWidth = features.meshRayQuery ? 0 : features.meshWideNodes ? 4 : 2;
    }
  }

  // The per-frame outputs (ray counters, the accumulator, SDF step counts, AOVs, the refinement
  // list, a readback copy where the accumulator is not mapped), bound where the shader binds them.
  void createOutputs(const SceneDesc& local, const PlacedScene& placed) {
    bool bound = features.outputsBound(), countSteps = features.countsSdfSteps();
    size_t counterBytes = plan.dispatches.size() * VKM_COUNTER_COUNT * sizeof(uint32_t);
    counters = Buffer(ctx, counterBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      MemoryUse::Readback, "ray counters");
    program->bindBuffer(VKM_BINDING_COUNTERS, counters.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    VkDeviceSize imageBytes = accumulatorBytes();
    VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    if (!bound) storage |= VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
    accumulator = Buffer(ctx, imageBytes, storage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                         MemoryUse::Device, "accumulator");
    if (bound) program->bindBuffer(VKM_BINDING_OUTPUT, accumulator.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    if (countSteps) {
      sdfStats = Buffer(ctx, VkDeviceSize(frame.width) * frame.height * 4 * sizeof(uint32_t),
                        storage | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                        MemoryUse::Readback, "SDF step counts");
      if (bound) program->bindBuffer(VKM_BINDING_SDF_STATS, sdfStats.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    }
    if (features.aovs) {
      aovs = Buffer(ctx, aovBytes(), storage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback, "auxiliary outputs");
      if (bound) program->bindBuffer(VKM_BINDING_AOVS, aovs.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
      objectIds(local, placed);
    }
    if (features.refineList) {
      refineList = Buffer(ctx, (VkDeviceSize(frame.width) * frame.height + 1) * sizeof(uint32_t), storage,
                          MemoryUse::Upload, "refine list");
      if (bound) program->bindBuffer(VKM_BINDING_REFINE_LIST, refineList.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
      const uint32_t none = 0;  // an empty list until the first refinement (the warm-up shades nothing)
      refineList.write(&none, sizeof none);
    }
    // CPU devices and unified memory: read the accumulator in place; otherwise copy it out.
    if (!accumulator.mapped())
      readback = Buffer(ctx, imageBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback, "readback");
  }

  void createCommandBuffer() {
    if (ctx.info().timestamps) timestamps = TimestampPool(ctx, 2 * static_cast<uint32_t>(plan.dispatches.size()));
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = ctx.commandPool();
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VKM_CHECK(vkAllocateCommandBuffers(ctx.device(), &alloc, &cmd));
    VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VKM_CHECK(vkCreateFence(ctx.device(), &fenceInfo, nullptr, &fence));
  }

  void build() {
    SceneDesc local = cameraRelative(scene, origin);
    PlacedScene placed = placeScene(local);
    features = scenePlan(local, placed, settings.precision);
    features.multiView = frame.viewCount > 1;
    features.sdfStats = settings.sdfStats;
    features.aovs = settings.aovs;
    features.transparentBackground = settings.transparentBackground;
    features.meshRayQuery = useRayQuery();
    features.meshTexels = !features.meshRayQuery && useMeshTexels(settings.meshFetch, scene, ctx.info());
    features.meshPackets = settings.meshPackets && packetsFit(features) &&
                           ctx.info().subgroupSize == 8 && ctx.info().subgroupShuffle;
    features = withSettings(features);
    // A cold packet shader pays for itself past about 25M pixel samples in one frame: its JIT
    // cost 3.6 s more than the ray-by-ray one's on the 1M-triangle benchmark (lavapipe, 2 cores),
    // and it saved 0.3 s a 1920 x 1080 frame (2M pixel samples).
    const uint64_t pixelSamples = uint64_t(frame.width) * frame.height * frame.samplesPerPixel;
    if (features.meshPackets && settings.packetsOnlyWhenCached && pixelSamples < kColdPacketsPayOffSamples &&
        !shaderInCache({"render_packets.comp", features.defines(), features.sdfCode})) {
      features.meshPackets = false;
      setup.meshPacketsSkippedCold = true;
    }
    specialization = sceneSpecialization(local, placed, frame, features);
    textureKeys = imageTextures(scene);
    setup.features = features.describe();

    planFrame(placed);

    // The shader and its pipeline are made on a thread of their own while this one builds and
    // uploads the scene's buffers (BVHs, textures): neither needs the other until the bind. The
    // future joins the thread on every way out, an exception in either included.
    auto pipelineTask = std::async(std::launch::async, [this] { makeProgram(); });
    Stopwatch uploadWatch;
    sceneBuffers = std::make_unique<SceneBuffers>(ctx, local, placed, features, frame, settings.meshUploads);
    double sceneBuffersMs = uploadWatch.ms();
    pipelineTask.get();
    uploadWatch.restart();
    sceneBuffers->bind(*program);
    recordMeshStats();
    if (features.multiView) {
      Bytes initial = packViews(std::span<const CameraDesc>(&local.camera, 1), settings.precision, frame);
      views = Buffer(ctx, initial.size(), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload, "views");
      views.write(initial.data(), initial.size());
      program->bindBuffer(VKM_BINDING_VIEWS, views.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    }

    createOutputs(local, placed);
    setup.uploadMs = sceneBuffersMs + uploadWatch.ms();  // not the wait for the pipeline

    createCommandBuffer();
    if (settings.warmUp) setup.jitMs = warmUp();
    if (scene.quality.aaThreshold > 0 && frame.viewCount == 1 && !settings.refineList) buildRefiner();
  }

  // The region a cropped frame traces: the crop, and with adaptive antialiasing a pixel more on
  // each side, so the contrast test at the crop's edge sees the neighbours the whole frame has.
  RenderSettings::Crop tracedRegion() const {
    RenderSettings::Crop c = settings.crop;
    if (scene.quality.aaThreshold > 0 && !settings.refineList) {
      c.x0 = c.x0 > 0 ? c.x0 - 1 : 0;
      c.y0 = c.y0 > 0 ? c.y0 - 1 : 0;
      c.x1 = std::min(c.x1 + 1, frame.width);
      c.y1 = std::min(c.y1 + 1, frame.height);
    }
    return c;
  }

  // The dispatches clipped to the traced region: tiles outside it go, tiles across its edge shrink.
  std::vector<DispatchRegion> cropDispatches(const std::vector<DispatchRegion>& all) const {
    const RenderSettings::Crop c = tracedRegion();
    std::vector<DispatchRegion> kept;
    for (DispatchRegion r : all) {
      uint32_t x0 = std::max(r.x, c.x0), y0 = std::max(r.y, c.y0);
      uint32_t x1 = std::min(r.x + r.width, c.x1), y1 = std::min(r.y + r.height, c.y1);
      if (x0 >= x1 || y0 >= y1) continue;
      r.x = x0, r.y = y0, r.width = x1 - x0, r.height = y1 - y0;
      kept.push_back(r);
    }
    return kept;
  }

  // The pixels a frame traces: the crop's (and margin), or all.
  uint64_t tracedPixels() const {
    const RenderSettings::Crop c = tracedRegion();
    return c.active() ? uint64_t(c.x1 - c.x0) * (c.y1 - c.y0) : uint64_t(frame.width) * frame.height;
  }

  // Object ids of the AOVs: 1 + N for /objects/N; lights' shapes (/lights/L/shape) after the
  // objects, in the lights' order. The shader's primitive index (placed primitives sorted by kind,
  // then SDF objects, then mesh instances) maps to them.
  void objectIds(const SceneDesc& s, const PlacedScene& placed) {
    std::vector<std::string> where;
    for (const PlacedPrimitive& p : placed.primitives) where.push_back(s.primitives[p.source].where);
    for (const SdfObjectDesc& o : s.sdfObjects) where.push_back(o.where);
    for (const MeshInstanceDesc& m : s.meshInstances) where.push_back(m.where);
    auto objectIndex = [](const std::string& w) -> long {
      if (w.rfind("/objects/", 0) != 0) return -1;
      size_t end = w.find('/', 9);
      return std::strtol(w.substr(9, end == std::string::npos ? std::string::npos : end - 9).c_str(), nullptr, 10);
    };
    long objects = 0;
    for (const std::string& w : where) objects = std::max(objects, objectIndex(w) + 1);
    idNames.assign(size_t(objects), "");
    idOfPrimitive.assign(where.size(), 0);
    for (size_t i = 0; i < where.size(); ++i) {
      long n = objectIndex(where[i]);
      std::string name = n >= 0 ? "/objects/" + std::to_string(n) : where[i];
      if (n < 0) {  // a light's shape, or a primitive from elsewhere: ids after the objects
        auto found = std::find(idNames.begin() + objects, idNames.end(), name);
        n = long(found - idNames.begin());
        if (found == idNames.end()) idNames.push_back(name);
      } else {
        idNames[size_t(n)] = name;
      }
      idOfPrimitive[i] = uint32_t(n + 1);
    }
  }

  // Adaptive antialiasing's second pass: the same scene with aaSamples samples of its own (another
  // seed, so none repeats the first pass's), shading only the pixels of a mask. Ray by ray: a
  // packet would trace its masked-out rays anyway.
  void buildRefiner() {
    SceneDesc extra = scene;
    extra.quality.aaThreshold = 0;
    extra.quality.seed = refinementSeed(scene.quality.seed);
    RenderSettings s = settings;
    s.width = frame.width;
    s.height = frame.height;
    s.samplesPerPixel = scene.quality.aaSamples;
    s.refineList = true;
    s.crop = {};  // it shades the listed pixels, all inside the crop
    s.meshPackets = false;  // aovs and transparentBackground carry over: refined pixels merge both
    s.progress = {};
    refiner = std::make_unique<Renderer>(ctx, extra, s);
    const SetupStats& r = refiner->setupStats();
    setup.compileMs += r.compileMs;
    setup.pipelineMs += r.pipelineMs;
    setup.jitMs += r.jitMs;
  }

  // What the render settings and the device add to a scene's features (build and update agree).
  ShaderPlan withSettings(ShaderPlan f) const {
    f.constantKnobs = settings.constantKnobs;
    if (settings.uberShader) f = uberFeatures(f);
    f.refineList = settings.refineList;
    f.oneSamplePass = ctx.info().isCpu();
    f.outputAddresses = settings.outputAddresses ||
                        std::max(accumulatorBytes(), settings.aovs ? aovBytes() : 0) > ctx.info().maxStorageBufferRange;
    return f;
  }

  // At most this many samples a dispatch (0: any): one where the shader has no sample loop.
  uint32_t samplesPerPass() const { return features.oneSamplePass ? 1u : 0u; }

  // The dispatches of a refinement pass over `count` listed pixels: a grid VKM_REFINE_ROW wide.
  DispatchPlan refinePlan(uint32_t count) const {
    uint32_t rows = std::max(1u, (count + VKM_REFINE_ROW - 1) / VKM_REFINE_ROW);
    return planDispatches(
        {VKM_REFINE_ROW, rows, frame.samplesPerPixel, settings.tileSize, perSampleLoops, loopCap, samplesPerPass()});
  }

  // Pixels whose colour (display range, largest rgb difference) differs from one of their four
  // neighbours' by more than the threshold; returns how many.
  uint64_t contrastMask(const RenderedImage& image, double threshold, std::vector<uint32_t>& mask) const {
    const uint32_t w = image.width, h = image.height;
    mask.assign(size_t(w) * h, 0u);
    // Inside the crop only, whose neighbours were traced too (tracedRegion): a cropped frame
    // refines as the whole does.
    const RenderSettings::Crop& crop = settings.crop;
    const uint32_t xa = crop.active() ? crop.x0 : 0, ya = crop.active() ? crop.y0 : 0;
    const uint32_t xb = crop.active() ? crop.x1 : w, yb = crop.active() ? crop.y1 : h;
    auto value = [&](uint32_t x, uint32_t y, int c) { return std::clamp(image.rgb[(size_t(y) * w + x) * 3 + c], 0.0f, 1.0f); };
    auto differ = [&](uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1) {
      for (int c = 0; c < 3; ++c)
        if (double(std::abs(value(x0, y0, c) - value(x1, y1, c))) > threshold) return true;
      return false;
    };
    uint64_t marked = 0;
    for (uint32_t y = ya; y < yb; ++y)
      for (uint32_t x = xa; x < xb; ++x) {
        bool m = (x > 0 && differ(x, y, x - 1, y)) || (x + 1 < w && differ(x, y, x + 1, y)) ||
                 (y > 0 && differ(x, y, x, y - 1)) || (y + 1 < h && differ(x, y, x, y + 1));
        mask[size_t(y) * w + x] = m ? 1u : 0u;
        marked += m;
      }
    return marked;
  }

  // The refinement pass over `image` (the first pass's mean of spp samples): marked pixels become
  // the mean of all spp + aaSamples samples. Consistent, not unbiased: which pixels get more
  // samples depends on the first pass's own samples.
  void refine(RenderedImage& image, FrameStats& stats) {
    std::vector<uint32_t> mask;
    stats.refinedPixels = contrastMask(image, scene.quality.aaThreshold, mask);
    if (stats.refinedPixels == 0) return;
    std::vector<uint32_t> list{uint32_t(stats.refinedPixels)};
    for (size_t p = 0; p < mask.size(); ++p)
      if (mask[p]) list.push_back(uint32_t(p % frame.width) | uint32_t(p / frame.width) << 16);
    Impl& r = *refiner->impl_;
    r.refineList.write(list.data(), list.size() * sizeof(uint32_t));
    FrameStats extra;
    uint32_t spp = r.frame.samplesPerPixel;
    RenderedImage more = r.render(r.refinePlan(uint32_t(stats.refinedPixels)).dispatches, spp, spp, extra);
    const float a = float(frame.samplesPerPixel), b = float(scene.quality.aaSamples), total = a + b;
    for (size_t p = 0; p < mask.size(); ++p)
      if (mask[p]) {
        for (int c = 0; c < 3; ++c) image.rgb[p * 3 + c] = (image.rgb[p * 3 + c] * a + more.rgb[p * 3 + c] * b) / total;
        if (!image.aovs.empty()) mergeAovs(image.aovs, more.aovs, p, a, b);
      }
    stats.dispatchGpuMs += extra.dispatchGpuMs;
    stats.dispatchWallMs += extra.dispatchWallMs;
    stats.readbackMs += extra.readbackMs;
    stats.frameMs += extra.frameMs;
    uint64_t cameraRays = stats.refinedPixels * scene.quality.aaSamples;
    stats.primaryRays += cameraRays;
    stats.secondaryRays += extra.tracedRays - std::min(extra.tracedRays, cameraRays);
    stats.tracedRays += extra.tracedRays;
    stats.nonFiniteSamples += extra.nonFiniteSamples;
    stats.clampedSamples += extra.clampedSamples;
    stats.sdfOvershoots += extra.sdfOvershoots;
    stats.dispatches += extra.dispatches;
    stats.submissions += extra.submissions;
  }

  RenderedImage cropped(RenderedImage image) const {
    const RenderSettings::Crop& c = settings.crop;
    if (c.active()) return cropImage(image, c.x0, c.y0, c.x1 - c.x0, c.y1 - c.y0);
    return image;  // moved (a conditional expression here copied every frame's pixels)
  }

  // Pixel p of `more` (b samples) joins `into` (a samples): means weighted by the samples that hit.
  static void mergeAovs(AovImage& into, const AovImage& more, size_t p, float a, float b) {
    float hitsA = into.alpha[p] * a, hitsB = more.alpha[p] * b;
    if (hitsB > 0) {
      float wa = hitsA / (hitsA + hitsB), wb = hitsB / (hitsA + hitsB);
      auto mix = [&](std::vector<float>& x, const std::vector<float>& y, size_t n) {
        for (size_t c = 0; c < n; ++c) x[p * n + c] = x[p * n + c] * wa + y[p * n + c] * wb;
      };
      mix(into.position, more.position, 3);
      mix(into.normal, more.normal, 3);
      mix(into.depth, more.depth, 1);
      mix(into.albedo, more.albedo, 3);
      float len = std::sqrt(into.normal[3 * p] * into.normal[3 * p] + into.normal[3 * p + 1] * into.normal[3 * p + 1] +
                            into.normal[3 * p + 2] * into.normal[3 * p + 2]);
      if (len > 0)
        for (size_t c = 0; c < 3; ++c) into.normal[3 * p + c] /= len;
      if (into.id[p] == 0) into.id[p] = more.id[p];
    }
    into.alpha[p] = (hitsA + hitsB) / (a + b);
  }

  // The AOV sums of a frame of `accumulated` samples a pixel as means (AovImage).
  AovImage readAovs(size_t pixels, float accumulated) {
    aovs.invalidate();
    const auto* v = static_cast<const float*>(aovs.mapped());
    AovImage out;
    out.position.resize(pixels * 3);
    out.normal.resize(pixels * 3);
    out.depth.resize(pixels);
    out.albedo.resize(pixels * 3);
    out.id.resize(pixels);
    out.alpha.resize(pixels);
    auto finite = [](double x) { return std::isfinite(x) ? float(x) : 0.0f; };
    for (size_t p = 0; p < pixels; ++p) {
      const float* a = v + 12 * p;
      float hits = a[3];
      out.alpha[p] = std::clamp(hits / accumulated, 0.0f, 1.0f);
      if (!(hits > 0)) continue;
      double inv = 1.0 / double(hits);
      auto at = [&](int i) { return double(a[i]) * inv; };
      double n[3] = {at(4), at(5), at(6)};
      double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (int c = 0; c < 3; ++c) {
        out.position[3 * p + c] = finite(at(c) + origin[c]);  // back from camera-relative to world
        out.normal[3 * p + c] = len > 0 ? finite(n[c] / len) : 0.0f;
        out.albedo[3 * p + c] = finite(at(8 + c));
      }
      out.depth[p] = finite(at(7));
      uint32_t primitive;
      std::memcpy(&primitive, &a[11], sizeof primitive);
      out.id[p] = primitive > 0 && primitive <= idOfPrimitive.size() ? idOfPrimitive[primitive - 1] : 0u;
    }
    return out;
  }

  // One workgroup of one sample, twice: the first pays the driver's lazy JIT (llvmpipe compiles
  // a pipeline at its first dispatch), the second is what such a dispatch costs warm. Returns the
  // difference. The accumulator it writes is overwritten by the first pass of every frame.
  double warmUp() {
    std::vector<DispatchRegion> one{{0, 0, std::min(frame.width, 8u), std::min(frame.height, 8u), 0, 1, true}};
    double ms[2];
    for (double& m : ms) {
      record(one, 0, 1, 0);
      Stopwatch watch;
      submitAndWait();
      m = watch.ms();
    }
    return std::max(0.0, ms[0] - ms[1]);
  }

  // A frame's first commands: the counters cleared, and the outputs no dispatch writes.
  void recordFrameStart(const DispatchRegion& first) {
    vkCmdFillBuffer(cmd, counters.handle(), 0, VK_WHOLE_SIZE, 0);
    // A refinement pass writes only its listed pixels; the rest must read as nothing traced
    // (the frame's ray count sums every pixel), not as a previous pass's or the allocation's bytes.
    // So must the pixels outside a crop, which no dispatch writes (cleared when a frame starts
    // afresh, not when progressive samples add to it).
    bool crop = settings.crop.active() && first.firstPass;
    if (features.refineList || crop) vkCmdFillBuffer(cmd, accumulator.handle(), 0, VK_WHOLE_SIZE, 0);
    if (crop && aovs.handle()) vkCmdFillBuffer(cmd, aovs.handle(), 0, VK_WHOLE_SIZE, 0);
    if (crop && sdfStats.handle()) vkCmdFillBuffer(cmd, sdfStats.handle(), 0, VK_WHOLE_SIZE, 0);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
  }

  // Records dispatches [first, last) into one submission; the first also clears, and the frame's
  // last makes the frame visible to the host (`readBack`).
  void record(const std::vector<DispatchRegion>& dispatches, size_t first, size_t last, uint32_t submission,
              bool readBack = false) {
    VKM_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VKM_CHECK(vkBeginCommandBuffer(cmd, &begin));
    if (first == 0) recordFrameStart(dispatches[0]);
    if (timestamps.valid()) {
      vkCmdResetQueryPool(cmd, timestamps.handle(), 2 * submission, 2);
      vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, timestamps.handle(), 2 * submission);
    }
    program->bind(cmd);
    for (size_t i = first; i < last; ++i) {
      const DispatchRegion& r = dispatches[i];
      // A later pass over the same pixels reads what the previous pass wrote.
      if (!r.firstPass && (i == first || dispatches[i - 1].firstPass != r.firstPass ||
                           dispatches[i - 1].sampleBegin != r.sampleBegin))
        memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
      BlockGrid grid = blockGrid(r.width, r.height, ctx.info().isCpu() ? cpuThreads : 1u);
      auto lo = [](const Buffer& b) { return static_cast<uint32_t>(b.deviceAddress()); };
      auto hi = [](const Buffer& b) { return static_cast<uint32_t>(b.deviceAddress() >> 32); };
      gpu::LayoutF::DispatchParams params{.tileX = r.x,
                                          .tileY = r.y,
                                          .tileWidth = r.width,
                                          .tileHeight = r.height,
                                          .sampleBegin = r.sampleBegin,
                                          .sampleEnd = r.sampleEnd,
                                          .counterSlot = static_cast<uint32_t>(i),
                                          .firstPass = r.firstPass ? 1u : 0u,
                                          .blocksX = grid.blocksX,
                                          .blockCount = grid.blockCount,
                                          .rows = grid.rows,
                                          .outputLo = lo(accumulator),
                                          .outputHi = hi(accumulator),
                                          .sdfStatsLo = lo(sdfStats),
                                          .sdfStatsHi = hi(sdfStats),
                                          .refineLo = lo(refineList),
                                          .refineHi = hi(refineList),
                                          .aovLo = lo(aovs),
                                          .aovHi = hi(aovs)};
      program->pushConstants(cmd, &params, sizeof(params));
      vkCmdDispatch(cmd, grid.columns, grid.rows, 1);
    }
    if (timestamps.valid())
      vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, timestamps.handle(), 2 * submission + 1);
    if (readBack) recordReadback();
    VKM_CHECK(vkEndCommandBuffer(cmd));
  }

  // Makes the frame visible to the host: a barrier, and a copy where the accumulator is not mapped.
  // At the end of the frame's last submission, after its closing timestamp, so the GPU dispatch
  // figure excludes it and it costs no submission of its own.
  void recordReadback() {
    memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                  VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                  VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_HOST_READ_BIT);
    if (readback.handle()) {
      VkBufferCopy copy{0, 0, accumulator.size()};
      vkCmdCopyBuffer(cmd, accumulator.handle(), readback.handle(), 1, &copy);
      memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                    VK_ACCESS_HOST_READ_BIT);
    }
  }

  void submitAndWait() {
    VKM_CHECK(vkResetFences(ctx.device(), 1, &fence));
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    VKM_CHECK(vkQueueSubmit(ctx.queue(), 1, &submit, fence));
    VKM_CHECK(vkWaitForFences(ctx.device(), 1, &fence, VK_TRUE, UINT64_MAX));
  }

  // The dispatches a frame's first submission takes: as many as the budget holds at the last
  // submission's cost a dispatch, 1 for the first frame.
  size_t learnedBatch(size_t count) const {
    if (lastDispatchMs <= 0) return 1;
    return std::clamp<size_t>(static_cast<size_t>(settings.submitBudgetMs / lastDispatchMs), 1, count);
  }

  // Submits `dispatches` in batches sized to the submission budget, reporting progress in pixel
  // samples (edge tiles are smaller), and times them.
  void runDispatches(const std::vector<DispatchRegion>& dispatches, FrameStats& stats) {
    auto samples = [](const DispatchRegion& r) { return uint64_t(r.width) * r.height * (r.sampleEnd - r.sampleBegin); };
    uint64_t work = 0, worked = 0;
    for (const DispatchRegion& r : dispatches) work += samples(r);
    // The first batch from the last frame's cost a dispatch (a frame's submissions cost the
    // dispatches' tail and a wake-up each: lavapipe, 1080p spheres.json, 6 a frame without this).
    size_t done = 0, batch = learnedBatch(dispatches.size());
    uint32_t submission = 0;
    while (done < dispatches.size()) {
      size_t last = std::min(dispatches.size(), done + batch);
      record(dispatches, done, last, submission, last == dispatches.size());
      Stopwatch submitWatch;
      submitAndWait();
      double ms = submitWatch.ms();
      stats.dispatchWallMs += ms;
      if (timestamps.valid()) stats.dispatchGpuMs += timestamps.elapsedNs(2 * submission, 2 * submission + 1) * 1e-6;
      // Grow or shrink the batch so a submission takes about the budget.
      double perDispatch = std::max(ms / double(last - done), 1e-3);
      batch = std::clamp<size_t>(static_cast<size_t>(settings.submitBudgetMs / perDispatch), 1, 2 * (last - done));
      lastDispatchMs = perDispatch;
      for (size_t i = done; i < last; ++i) worked += samples(dispatches[i]);
      done = last;
      ++submission;
      const DispatchRegion& r = dispatches[last - 1];
      if (settings.progress)
        settings.progress(worked, work, "sample " + std::to_string(r.sampleEnd) + "/" + std::to_string(frame.samplesPerPixel));
    }
    if (settings.progress) settings.progress(work, work, "");
    stats.submissions = submission;
    stats.dispatches = static_cast<uint32_t>(dispatches.size());
    if (!timestamps.valid()) stats.dispatchGpuMs = stats.dispatchWallMs;
  }

  // The per-dispatch counters summed; the SDF step counts summed and kept per pixel (divided by
  // the samples).
  void readCounters(size_t dispatchCount, float scale, RenderedImage& image, FrameStats& stats) {
    counters.invalidate();
    const auto* c = static_cast<const uint32_t*>(counters.mapped());
    for (size_t i = 0; i < dispatchCount; ++i) {
      stats.nonFiniteSamples += c[i * VKM_COUNTER_COUNT + VKM_COUNTER_NONFINITE];
      stats.clampedSamples += c[i * VKM_COUNTER_COUNT + VKM_COUNTER_CLAMPED];
      stats.sdfOvershoots += c[i * VKM_COUNTER_COUNT + VKM_COUNTER_SDF_OVERSHOOTS];
    }
    if (!sdfStats.handle()) return;
    sdfStats.invalidate();
    const auto* counts = static_cast<const uint32_t*>(sdfStats.mapped());
    size_t pixels = size_t(frame.width) * frame.height;
    image.sdfSteps.resize(pixels);
    for (size_t p = 0; p < pixels; ++p) {
      const uint32_t* n = counts + 4 * p;
      stats.sdf.steps += n[0];
      stats.sdf.marches += n[1];
      stats.sdf.stepLimitHits += n[2];
      stats.sdf.maxSteps = std::max(stats.sdf.maxSteps, n[3]);
      image.sdfSteps[p] = float(n[0]) * scale;
    }
  }

  // Runs `dispatches` (which trace `traced` samples a pixel) and reads back the accumulator
  // divided by `accumulated` samples.
  RenderedImage render(const std::vector<DispatchRegion>& dispatches, uint32_t traced, uint32_t accumulated,
                       FrameStats& stats) {
    Stopwatch frameWatch;
    stats = {};
    runDispatches(dispatches, stats);

    Stopwatch readWatch;
    Buffer& result = readback.handle() ? readback : accumulator;
    result.invalidate();
    RenderedImage image;
    image.width = frame.width;
    image.height = frame.height;
    size_t pixels = size_t(frame.width) * frame.height;
    // The recycled frame's memory where there is one (a resize to its own size writes nothing).
    image.rgb = std::move(spareRgb);
    spareRgb = {};
    image.rgb.resize(pixels * 3);
    const auto* src = static_cast<const float*>(result.mapped());
    const float scale = 1.0f / static_cast<float>(accumulated);
    uint64_t rays = convertAccumulator(src, image.rgb.data(), pixels, scale);
    readCounters(dispatches.size(), scale, image, stats);
    if (aovs.handle()) {
      image.aovs = readAovs(pixels, float(accumulated));
      image.idNames = idNames;
    }
    // Every sample traces exactly one camera ray; the rest are shadow, reflected and refracted rays.
    stats.tracedRays = rays;
    stats.primaryRays = (features.refineList ? uint64_t(pixels) : tracedPixels()) * traced;
    stats.secondaryRays = rays - std::min(rays, stats.primaryRays);
    stats.readbackMs = readWatch.ms();
    stats.frameMs = frameWatch.ms();
    return image;
  }
};

uint32_t refinementSeed(uint32_t seed) { return seed ^ 0xadab7ed1u; }

bool autoPrefersRayQuery(const DeviceInfo& device) { return device.rayQuery && !device.isCpu(); }

Renderer::Renderer(const Context& ctx, const SceneDesc& scene, const RenderSettings& settings)
    : impl_(std::make_unique<Impl>(ctx, scene, settings)) {
  Impl& m = *impl_;
  m.frame.width = settings.width ? settings.width : scene.width;
  m.frame.height = settings.height ? settings.height : scene.height;
  m.frame.samplesPerPixel = settings.samplesPerPixel ? settings.samplesPerPixel : scene.samplesPerPixel;
  if (settings.views > 1) {
    // A near-square grid of views: the whole image is their tiles, row by row.
    FrameSetup& f = m.frame;
    f.viewWidth = f.width;
    f.viewHeight = f.height;
    f.viewCount = settings.views;
    f.viewsX = static_cast<uint32_t>(std::ceil(std::sqrt(double(settings.views))));
    f.width = f.viewWidth * f.viewsX;
    f.height = f.viewHeight * ((settings.views + f.viewsX - 1) / f.viewsX);
  }
  const RenderSettings::Crop& c = settings.crop;
  if (c.active()) {
    if (settings.views > 1) fail(ErrorKind::Input, "crop: not with multi-view rendering");
    if (!(c.x0 < c.x1 && c.y0 < c.y1 && c.x1 <= m.frame.width && c.y1 <= m.frame.height))
      fail(ErrorKind::Input, scene.file + ": crop " + std::to_string(c.x0) + "," + std::to_string(c.y0) + "," +
                                 std::to_string(c.x1) + "," + std::to_string(c.y1) + ": must be x0,y0,x1,y1 with x0 < x1 <= " +
                                 std::to_string(m.frame.width) + " and y0 < y1 <= " + std::to_string(m.frame.height) +
                                 " (the image's size; x1 and y1 exclusive)");
  }
  m.checkLimits();
  m.build();
}

Renderer::~Renderer() = default;

bool Renderer::update(const SceneDesc& next) {
  Impl& m = *impl_;
  const RenderSettings& s = m.settings;
  uint32_t width = s.width ? s.width : next.width, height = s.height ? s.height : next.height;
  uint32_t spp = s.samplesPerPixel ? s.samplesPerPixel : next.samplesPerPixel;
  bool multi = m.frame.viewCount > 1;
  if ((multi ? m.frame.viewWidth : m.frame.width) != width || (multi ? m.frame.viewHeight : m.frame.height) != height ||
      spp != m.frame.samplesPerPixel)
    return false;
  // The scene goes to the GPU relative to this frame's camera, as a renderer built for it would
  // place it (a batch frame equals its single render).
  glm::dvec3 origin = renderOrigin(next.camera.position);
  SceneDesc local = cameraRelative(next, origin);
  PlacedScene placed = placeScene(local);
  ShaderPlan features = scenePlan(local, placed, m.settings.precision);
  features.multiView = multi;
  features.sdfStats = m.settings.sdfStats;
  features.aovs = m.settings.aovs;
  features.transparentBackground = m.settings.transparentBackground;
  features.meshRayQuery = m.features.meshRayQuery;
  features.meshTexels = m.features.meshTexels;
  features.meshPackets = m.features.meshPackets;
  features = m.withSettings(features);
  // Meshes are built once per renderer: other meshes or materials need a new one; moved instances
  // (or a moved origin) only new instance records and top level.
  if (next.meshes.size() != m.scene.meshes.size() || next.meshInstances.size() != m.scene.meshInstances.size())
    return false;
  bool instancesMoved = origin != m.origin;
  for (size_t i = 0; i < next.meshInstances.size(); ++i) {
    if (next.meshInstances[i].material != m.scene.meshInstances[i].material ||
        next.meshes[next.meshInstances[i].mesh].mesh != m.scene.meshes[m.scene.meshInstances[i].mesh].mesh)
      return false;
    instancesMoved = instancesMoved || next.meshInstances[i].worldFromObject != m.scene.meshInstances[i].worldFromObject;
  }
  if (features != m.features) return false;
  if (sceneSpecialization(local, placed, m.frame, features) != m.specialization) return false;
  if (m.refiner || next.quality.aaThreshold > 0) return false;  // the refinement pass is built per scene
  if (imageTextures(next) != m.textureKeys) return false;
  if (instancesMoved && !next.meshInstances.empty() && !m.sceneBuffers->updateMeshInstances(local, m.settings.precision))
    return false;
  m.lastUploadBytes = m.sceneBuffers->update(local, placed, m.settings.precision, m.frame);
  if (m.features.aovs) m.objectIds(local, placed);
  m.scene = next;
  m.origin = origin;
  return true;
}

size_t Renderer::lastUploadBytes() const { return impl_->lastUploadBytes; }

std::vector<RenderedImage> Renderer::renderViews(std::span<const CameraDesc> cameras, FrameStats* stats) {
  Impl& m = *impl_;
  const FrameSetup& f = m.frame;
  if (f.viewCount <= 1 || cameras.empty() || cameras.size() > f.viewCount)
    fail(ErrorKind::Internal, "renderViews: this renderer takes 1 to " + std::to_string(f.viewCount) + " views");
  std::vector<CameraDesc> relative;
  for (const CameraDesc& c : cameras) {
    if (renderOrigin(c.position) != m.origin)
      fail(ErrorKind::Internal, "renderViews: the views' cameras must share the renderer's origin (renderOrigin)");
    relative.push_back(cameraRelative(c, m.origin));
  }
  Bytes bytes = packViews(relative, m.settings.precision, f);
  m.views.write(bytes.data(), bytes.size());
  RenderedImage atlas = render(stats);
  std::vector<RenderedImage> images(cameras.size());
  for (size_t v = 0; v < cameras.size(); ++v)
    images[v] = cropImage(atlas, uint32_t(v % f.viewsX) * f.viewWidth, uint32_t(v / f.viewsX) * f.viewHeight,
                          f.viewWidth, f.viewHeight);
  if (stats) {  // render() took every grid cell for a camera ray; only the active views traced
    uint64_t primary = uint64_t(f.viewWidth) * f.viewHeight * f.samplesPerPixel * cameras.size();
    stats->primaryRays = primary;
    stats->secondaryRays = stats->tracedRays - std::min(stats->tracedRays, primary);
  }
  return images;
}

RenderedImage Renderer::render(FrameStats* stats) {
  FrameStats local;
  FrameStats& s = stats ? *stats : local;
  uint32_t spp = impl_->frame.samplesPerPixel;
  RenderedImage image = impl_->render(impl_->plan.dispatches, spp, spp, s);
  if (impl_->refiner) impl_->refine(image, s);
  return impl_->cropped(std::move(image));
}

void Renderer::recycle(RenderedImage&& image) {
  if (image.rgb.capacity() > impl_->spareRgb.capacity()) impl_->spareRgb = std::move(image.rgb);
}

RenderedImage Renderer::renderSamples(uint32_t begin, uint32_t end, FrameStats* stats) {
  Impl& m = *impl_;
  if (!(begin < end && end <= m.frame.samplesPerPixel))
    fail(ErrorKind::Internal, "renderSamples: samples [" + std::to_string(begin) + ", " + std::to_string(end) +
                                  ") outside the frame's " + std::to_string(m.frame.samplesPerPixel));
  std::vector<DispatchRegion> dispatches;
  uint32_t step = m.samplesPerPass() ? m.samplesPerPass() : end - begin;
  for (uint32_t s = begin; s < end; s += step)
    for (const DispatchRegion& r : m.plan.dispatches)
      if (r.firstPass) dispatches.push_back({r.x, r.y, r.width, r.height, s, std::min(end, s + step), s == 0});
  FrameStats local;
  return m.cropped(m.render(dispatches, end - begin, end, stats ? *stats : local));
}

const SetupStats& Renderer::setupStats() const { return impl_->setup; }
uint32_t Renderer::width() const { return impl_->frame.width; }
uint32_t Renderer::height() const { return impl_->frame.height; }
uint32_t Renderer::samplesPerPixel() const { return impl_->frame.samplesPerPixel; }

}  // namespace vkm
