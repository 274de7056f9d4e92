#pragma once
#include <nlohmann/json.hpp>

#include <string>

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
};

nlohmann::json deviceJson(const DeviceInfo& d);
nlohmann::json renderStatsJson(const RenderReport& r);
// Steps of a frame counted with RenderSettings::sdfStats; steps/s over `dispatchMs`.
nlohmann::json sdfStatsJson(const SdfStats& s, double dispatchMs);
// Mesh triangles, BVH build and device memory of a renderer (its setup).
nlohmann::json meshStatsJson(const SetupStats& s);
// "-" prints to stdout; otherwise written atomically.
void writeStatsJson(const std::string& path, const nlohmann::json& j);
void checkStatsPath(const std::string& path);

}  // namespace vkm::cli
