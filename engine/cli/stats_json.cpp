#include "cli/stats_json.h"

#include <cstdio>

#include "cache/disk_cache.h"
#include "core/cpu_vector_width.h"
#include "core/threads.h"
#include "io/atomic_file.h"
#include "shader/compiler.h"
#include "vulkan/compute_program.h"

namespace vkm::cli {

nlohmann::json deviceJson(const DeviceInfo& d) {
  return {{"name", d.name},        {"type", d.typeName()},          {"driver", d.driverName},
          {"driver_info", d.driverInfo}, {"vulkan", d.apiVersionString()}};
}

nlohmann::json sdfStatsJson(const SdfStats& s, double dispatchMs) {
  return {{"steps", s.steps},
          {"marches", s.marches},
          {"mean_steps_per_march", s.meanSteps()},
          {"max_steps", s.maxSteps},
          {"step_limit_hits", s.stepLimitHits},
          {"steps_per_s", dispatchMs > 0 ? double(s.steps) / (dispatchMs * 1e-3) : 0.0}};
}

nlohmann::json meshStatsJson(const SetupStats& s) {
  return {{"backend", s.meshBackend},    {"fetch", s.meshFetch},         {"packets", s.meshPackets},
          {"bvh_width", s.meshBvhWidth},
          {"packets_skipped_cold", s.meshPacketsSkippedCold},
          {"triangles", s.meshTriangles}, {"instances", s.meshInstances}, {"bvh_nodes", s.meshNodes},
          {"bvh_build_ms", s.bvhBuildMs}, {"bvhs_cached", s.bvhsCached}, {"accel_build_ms", s.accelBuildMs}, {"write_ms", s.meshWriteMs},
          {"gpu_bytes", s.meshGpuBytes}};
}

nlohmann::json shaderJson(const SetupStats& s) {
  ShaderCounters c = shaderCounters();
  DiskCacheCounters d = processCache().counters();
  return {{"spirv", s.spirvSource},
          {"glslang_compiles", c.compiles},
          {"spirv_memory_hits", c.memoryHits},
          {"spirv_disk_hits", c.diskHits},
          {"pipelines_created", ComputeProgram::created()},
          {"cache_folder", processCache().enabled() ? processCache().folder().string() : ""},
          {"cache", {{"hits", d.hits}, {"misses", d.misses}, {"rejected", d.rejected}, {"stores", d.stores}}}};
}

nlohmann::json renderStatsJson(const RenderReport& r) {
  double seconds = r.frame.dispatchGpuMs * 1e-3;
  nlohmann::json j = {
      {"scene", r.scene},
      {"device", deviceJson(r.device)},
      {"threads", threadCount()},
      {"cpu_vector_width", cpuVectorWidth() ? nlohmann::json(cpuVectorWidth()) : nlohmann::json("native")},
      {"width", r.width},
      {"height", r.height},
      {"samples_per_pixel", r.spp},
      {"features", r.setup.features},
      {"times_ms",
       {{"load", r.loadMs},
        {"compile", r.setup.compileMs},
        {"pipeline", r.setup.pipelineMs},
        {"jit", r.setup.jitMs},
        {"upload", r.setup.uploadMs},
        {"dispatch", r.frame.dispatchGpuMs},
        {"dispatch_wall", r.frame.dispatchWallMs},
        {"readback", r.frame.readbackMs},
        {"encode", r.encodeMs},
        {"to_first_dispatch", r.toFirstDispatchMs},
        {"total", r.totalMs}}},
      {"rays",
       {{"primary", r.frame.primaryRays},
        {"secondary", r.frame.secondaryRays},
        {"total", r.frame.rays()},
        {"mrays_per_s", seconds > 0 ? double(r.frame.rays()) / seconds * 1e-6 : 0.0}}},
      {"non_finite_samples", r.frame.nonFiniteSamples},
      {"clamped_samples", r.frame.clampedSamples},
      {"sdf_overshoots", r.frame.sdfOvershoots},
      {"refined_pixels", r.frame.refinedPixels},
      {"dispatches", r.frame.dispatches},
      {"submissions", r.frame.submissions},
      {"shader", shaderJson(r.setup)},
  };
  if (r.frame.sdf.marches) j["sdf"] = sdfStatsJson(r.frame.sdf, r.frame.dispatchGpuMs);
  if (!r.choice.is_null()) j["choice"] = r.choice;
  if (r.setup.meshInstances) j["mesh"] = meshStatsJson(r.setup);
  return j;
}

void writeStatsJson(const std::string& path, const nlohmann::json& j) {
  if (path == "-") {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  writeFileAtomically(path, j.dump(2) + "\n");
}

void checkStatsPath(const std::string& path) { checkWritablePath(path); }

}  // namespace vkm::cli
