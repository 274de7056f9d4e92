#pragma once
#include <nlohmann/json.hpp>

#include <string>

#include "accuracy/image_metrics.h"
#include "render/render_types.h"
#include "vulkan/context.h"

namespace vkm::cli {

struct RenderReport {
  std::string scene;
  DeviceInfo device;
  SetupStats setup;
  FrameStats frame;
  uint32_t width, height, spp;
  double loadMs, encodeMs, totalMs;
  double toFirstDispatchMs;  // from the command's start to its first frame's dispatch
  nlohmann::json choice;  // --max-error / --budget-ms: the setting chosen (null otherwise)
};

nlohmann::json deviceJson(const DeviceInfo& d);
nlohmann::json renderStatsJson(const RenderReport& r);
// Steps of a frame counted with RenderSettings::sdfStats; steps/s over `dispatchMs`.
nlohmann::json sdfStatsJson(const SdfStats& s, double dispatchMs);
// Mesh triangles, BVH build and device memory of a renderer (its setup).
nlohmann::json meshStatsJson(const SetupStats& s);
// Where the shader came from and the process's compile, cache and pipeline counters.
nlohmann::json shaderJson(const SetupStats& s);
// "-" prints to stdout; otherwise written atomically.
void writeStatsJson(const std::string& path, const nlohmann::json& j);
void checkStatsPath(const std::string& path);

}  // namespace vkm::cli
