#include "accuracy/trade.h"

#include <algorithm>
#include <span>
#include <cmath>
#include <cstring>
#include <set>

#include "cache/disk_cache.h"
#include "core/error.h"
#include "core/timer.h"
#include "io/progress.h"
#include "render/renderer.h"
#include "scene/quality_preset.h"
#include "shader/compiler.h"
#include "vulkan/context.h"

namespace vkm {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The reference: cached by everything that decides its pixels (scene text, size, samples, shaders).
std::string referenceKey(const std::string& sceneText, const TradeOptions& o, uint32_t w, uint32_t h) {
  return "reference v1\n" + shaderCompilerIdentity() + "\n" + std::to_string(w) + "x" + std::to_string(h) + " spp " +
         std::to_string(o.referenceSpp) + "\n" + sceneText;
}

std::vector<std::byte> packImage(const RenderedImage& image) {
  std::vector<std::byte> bytes(8 + image.rgb.size() * sizeof(float));
  uint32_t size[2] = {image.width, image.height};
  std::memcpy(bytes.data(), size, 8);
  std::memcpy(bytes.data() + 8, image.rgb.data(), image.rgb.size() * sizeof(float));
  return bytes;
}

std::optional<RenderedImage> unpackImage(std::span<const std::byte> bytes, uint32_t w, uint32_t h) {
  uint32_t size[2];
  if (bytes.size() < 8) return std::nullopt;
  std::memcpy(size, bytes.data(), 8);
  if (size[0] != w || size[1] != h || bytes.size() != 8 + size_t(w) * h * 3 * sizeof(float)) return std::nullopt;
  RenderedImage image;
  image.width = w;
  image.height = h;
  image.rgb.resize(size_t(w) * h * 3);
  std::memcpy(image.rgb.data(), bytes.data() + 8, image.rgb.size() * sizeof(float));
  return image;
}

class Sweep {
 public:
  Sweep(const Context& ctx, const SceneDesc& scene, const TradeOptions& options, RenderSettings base)
      : ctx_(ctx), scene_(scene), options_(options), base_(base) {}

  // Times and measures one setting against the reference.
  TradePoint measure(TradePoint point, const RenderedImage& reference, RenderedImage* image = nullptr) {
    SceneDesc scene = scene_;
    RenderSettings settings = base_;
    applyTradePoint(point, scene, settings);
    Renderer renderer(ctx_, scene, settings);  // set-up and the JIT happen here, off the clock
    const SetupStats& setup = renderer.setupStats();
    point.setupMs = setup.compileMs + setup.pipelineMs + setup.jitMs;
    FrameStats stats;
    RenderedImage out = renderer.render(&stats);  // warm-up frame
    // Slow settings take fewer timed frames (at least 3, for a median): a sweep stays minutes.
    uint32_t frames = options_.frames;
    if (stats.frameMs > 0) frames = std::clamp(uint32_t(2000.0 / stats.frameMs), std::min(3u, frames), frames);
    std::vector<double> dispatch, frame;
    for (uint32_t i = 0; i < frames; ++i) {
      renderer.recycle(std::move(out));  // the next frame converts into this one's memory
      out = renderer.render(&stats);
      dispatch.push_back(stats.dispatchGpuMs);
      frame.push_back(stats.frameMs);
    }
    point.dispatchMs = median(dispatch);
    point.frameMs = median(frame);
    point.rays = stats.rays();
    point.error = compareImages(out, reference);
    if (image) *image = std::move(out);
    if (options_.log) {
      char line[256];
      std::snprintf(line, sizeof line, "%-11s %-40s %9.2f ms  %s %.4g  (set-up %.0f ms)", point.group.c_str(),
                    point.label.c_str(), point.dispatchMs, options_.metric.c_str(),
                    metricValue(point.error, options_.metric), point.setupMs);
      options_.log(line);
    }
    return point;
  }

 private:
  const Context& ctx_;
  const SceneDesc& scene_;
  const TradeOptions& options_;
  RenderSettings base_;
};

TradePoint knobPoint(const std::string& group, KnobValues knobs) {
  TradePoint p;
  p.group = group;
  p.label = describeKnobs(knobs);
  p.knobs = std::move(knobs);
  return p;
}

}  // namespace

void applyTradePoint(const TradePoint& point, SceneDesc& scene, RenderSettings& settings) {
  if (!point.preset.empty()) {
    settings.precision = applyQualityPreset(scene, *parseQualityPreset(point.preset));
    settings.samplesPerPixel = 0;  // the preset's
  }
  applyKnobs(point.knobs, scene, settings);
}

void markPareto(std::vector<TradePoint>& points, const std::string& metric) {
  for (TradePoint& p : points) {
    double e = metricValue(p.error, metric);
    p.pareto = std::none_of(points.begin(), points.end(), [&](const TradePoint& q) {
      double f = metricValue(q.error, metric);
      return &q != &p && q.dispatchMs <= p.dispatchMs && f <= e && (q.dispatchMs < p.dispatchMs || f < e);
    });
  }
}

const TradePoint* fastestWithin(const std::vector<TradePoint>& points, const std::string& metric, double maxError) {
  const TradePoint* best = nullptr;
  for (const TradePoint& p : points)
    if (metricValue(p.error, metric) <= maxError && (!best || p.dispatchMs < best->dispatchMs)) best = &p;
  return best;
}

const TradePoint* mostAccurateWithin(const std::vector<TradePoint>& points, const std::string& metric, double budgetMs) {
  const TradePoint* best = nullptr;
  for (const TradePoint& p : points)
    if (p.dispatchMs <= budgetMs && (!best || metricValue(p.error, metric) < metricValue(best->error, metric))) best = &p;
  return best;
}

namespace {

// Which knobs: those the scene uses, or those asked for.
std::vector<const Knob*> sweptKnobs(const SceneDesc& scene, const TradeOptions& options) {
  std::vector<const Knob*> knobs;
  for (const Knob& k : knobTable()) {
    bool asked = std::find(options.knobs.begin(), options.knobs.end(), k.name) != options.knobs.end();
    if (options.knobs.empty() ? k.usedBy(scene) : asked) knobs.push_back(&k);
  }
  for (const std::string& name : options.knobs)
    if (!findKnob(name)) fail(ErrorKind::Input, "unknown knob '" + name + "'");
  return knobs;
}

// The reference, from the cache when the same scene, size and shaders made one before.
void renderReference(const Context& ctx, const SceneDesc& scene, const std::string& sceneText,
                     const TradeOptions& options, const RenderSettings& base, TradeResult& result) {
  std::string key = referenceKey(sceneText, options, result.width, result.height);
  if (auto bytes = processCache().load("reference", key))
    if (auto image = unpackImage(*bytes, result.width, result.height)) {
      result.reference = std::move(*image);
      result.referenceCached = true;
      return;
    }
  if (options.log) options.log("rendering the reference (double, " + std::to_string(options.referenceSpp) + " spp)");
  SceneDesc refScene = scene;
  RenderSettings refSettings = base;
  refSettings.precision = applyQualityPreset(refScene, QualityPreset::Reference);
  refSettings.samplesPerPixel = options.referenceSpp;
  refSettings.progress = Progress::bar("render", options.progress);
  Stopwatch watch;
  result.reference = Renderer(ctx, refScene, refSettings).render();
  result.referenceMs = watch.ms();
  processCache().store("reference", key, packImage(result.reference));
}

// The scene's own settings, then each knob one value at a time, then the presets.
std::vector<TradePoint> singleKnobPlan(const SceneDesc& scene, const RenderSettings& base,
                                       const std::vector<const Knob*>& knobs) {
  std::vector<TradePoint> plan{knobPoint("scene", {})};
  for (const Knob* k : knobs) {
    double own = k->current(scene, base);
    for (double v : k->sweep)
      if (v != own) plan.push_back(knobPoint("knob", {{k->name, v}}));
  }
  for (const char* preset : {"draft", "preview"}) {
    TradePoint p;
    p.group = "preset";
    p.preset = preset;
    p.label = std::string("preset ") + preset;
    plan.push_back(p);
  }
  return plan;
}

// Combinations: each spp value on its own front with each other knob's front values.
std::vector<TradePoint> combinationPlan(const std::vector<TradePoint>& measured, const std::vector<const Knob*>& knobs,
                                        const std::string& metric) {
  auto frontOf = [&](const std::string& name) {
    std::vector<TradePoint> own;
    for (const TradePoint& p : measured)
      if (p.group == "scene" || (p.group == "knob" && p.knobs.count(name))) own.push_back(p);
    markPareto(own, metric);
    std::vector<double> values;
    for (const TradePoint& p : own)
      if (p.pareto && p.group == "knob") values.push_back(p.knobs.at(name));
    return values;
  };
  std::vector<double> spps = frontOf("spp");
  std::vector<TradePoint> combos;
  for (const Knob* k : knobs) {
    if (k->name == "spp") continue;
    for (double v : frontOf(k->name))
      for (double s : spps) combos.push_back(knobPoint("combination", {{"spp", s}, {k->name, v}}));
  }
  return combos;
}

}  // namespace

TradeResult runTrade(const Context& ctx, const SceneDesc& scene, const std::string& sceneText,
                     const TradeOptions& options) {
  Stopwatch total;
  TradeResult result;
  result.scene = scene.file;
  result.device = ctx.info().name;
  result.width = options.width ? options.width : scene.width;
  result.height = options.height ? options.height : scene.height;
  result.referenceSpp = options.referenceSpp;
  result.metric = options.metric;
  metricValue({}, options.metric);  // an unknown metric fails before any work

  RenderSettings base;
  base.width = result.width;
  base.height = result.height;
  std::vector<const Knob*> knobs = sweptKnobs(scene, options);
  renderReference(ctx, scene, sceneText, options, base, result);

  Sweep sweep(ctx, scene, options, base);
  auto measureAll = [&](const std::vector<TradePoint>& plan, bool first) {
    Progress progress("trade", plan.size(), options.progress);
    for (size_t i = 0; i < plan.size(); ++i) {
      result.points.push_back(sweep.measure(plan[i], result.reference, first && i == 0 ? &result.sceneImage : nullptr));
      progress.update(i + 1);
    }
  };
  measureAll(singleKnobPlan(scene, base, knobs), true);
  if (options.combinations && findKnob("spp") && std::find(knobs.begin(), knobs.end(), findKnob("spp")) != knobs.end())
    measureAll(combinationPlan(result.points, knobs, options.metric), false);
  markPareto(result.points, options.metric);
  result.seconds = total.ms() * 1e-3;
  return result;
}

}  // namespace vkm
