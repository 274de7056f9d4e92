#pragma once
// Speed against accuracy, measured: renders a reference once, then each setting of the knobs a
// scene uses (one at a time, the presets, then combinations of the best), each timed warm (set-up
// and the driver's JIT paid before the clock starts, reported apart) and compared with the
// reference. The reference is double precision, many samples, every ray, with a seed of its own,
// so it shares no sample positions with the settings it measures.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "accuracy/image_metrics.h"
#include "accuracy/knobs.h"
#include "core/image.h"
#include "render/render_types.h"
#include "scene/scene_desc.h"

namespace vkm {

class Context;

struct TradeOptions {
  uint32_t width = 0, height = 0;    // the sweep's image size (0: the scene's)
  uint32_t frames = 5;               // timed frames a setting (median), after one warm-up frame; a
                                     // setting slower than 400 ms a frame takes fewer (at least 3)
  uint32_t referenceSpp = 256;
  std::vector<std::string> knobs;    // empty: every knob the scene uses
  std::string metric = "rmse";       // what the Pareto front and the picks minimise
  bool combinations = true;          // also combine the best values of spp with those of each knob
  bool progress = true;
  std::function<void(const std::string&)> log;  // a line a setting (may be empty)
};

struct TradePoint {
  std::string group;     // "scene", "knob", "preset" or "combination"
  std::string preset;    // applied first (empty: none)
  KnobValues knobs;      // then these, over the scene's own settings
  std::string label;     // e.g. "spp=16 warn-samples=1", "preset draft"
  double dispatchMs = 0; // median GPU time of the frame's dispatches
  double frameMs = 0;    // median whole frame (readback included)
  double setupMs = 0;    // compile + pipeline + JIT of this setting's renderer (not in the times above)
  uint64_t rays = 0;
  ImageMetrics error;
  bool pareto = false;   // no other point is both faster and more accurate
};

struct TradeResult {
  std::string scene;
  std::string device;
  uint32_t width = 0, height = 0, referenceSpp = 0;
  std::string metric;
  double referenceMs = 0;     // 0 when it came from the cache
  bool referenceCached = false;
  RenderedImage reference;    // linear RGB
  RenderedImage sceneImage;   // the scene's own setting, for crops of its worst regions
  std::vector<TradePoint> points;
  double seconds = 0;
};

// How a setting turns into a scene and render settings (preset first, then knobs).
void applyTradePoint(const TradePoint& point, SceneDesc& scene, RenderSettings& settings);

TradeResult runTrade(const Context& ctx, const SceneDesc& scene, const std::string& sceneText,
                     const TradeOptions& options);

// Marks the points no other point beats in both time and `metric`.
void markPareto(std::vector<TradePoint>& points, const std::string& metric);

// The fastest point whose `metric` is at most maxError / the most accurate one within budgetMs.
const TradePoint* fastestWithin(const std::vector<TradePoint>& points, const std::string& metric, double maxError);
const TradePoint* mostAccurateWithin(const std::vector<TradePoint>& points, const std::string& metric, double budgetMs);

}  // namespace vkm
