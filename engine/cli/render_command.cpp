#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "accuracy/trade.h"
#include "accuracy/trade_table.h"
#include "cli/commands.h"
#include "cli/stats_json.h"
#include "core/error.h"
#include "core/timer.h"
#include "io/image_writer.h"
#include "io/step_heat_map.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace vkm::cli {
namespace {

struct RenderOptions {
  std::string scene;
  std::string output = "vkmarch.png";
  std::string stats;
  std::string aov;        // "steps": also write the sphere-tracing steps per pixel
  std::string aovOutput;  // default: OUTPUT's name with _steps.png
  double maxError = -1;   // >= 0: the fastest measured setting with `metric` at most this
  double budgetMs = -1;   // >= 0: the most accurate measured setting within this many ms
  std::string metric = "rmse";
  CommonOptions common;
};

// --max-error / --budget-ms: picks a setting from the scene's trade table (measuring one first
// when there is none for this scene, size and device), applies it, and says what it chose.
nlohmann::json chooseSetting(const RenderOptions& opt, const Context& ctx, SceneDesc& scene, RenderSettings& settings) {
  // The table is measured at the render's own size when that is small, else at the reduced size
  // `vkmarch trade` uses (the error bound is then an estimate for the full size).
  uint32_t w = settings.width ? settings.width : scene.width, h = settings.height ? settings.height : scene.height;
  if (w > 320) defaultTradeSize(scene, w, h);
  std::string identity = sceneIdentity(opt.scene);
  std::string key = tradeTableKey(identity, w, h, ctx.info().name, opt.metric);
  std::optional<std::vector<TradePoint>> table = loadTradeTable(key);
  bool measured = !table;
  if (!table) {
    std::printf("no trade table for %s on this device yet: measuring one at %ux%u (as `vkmarch trade` does)\n",
                scene.file.c_str(), w, h);
    TradeOptions options;
    options.width = w;
    options.height = h;
    options.frames = 3;
    options.metric = opt.metric;
    options.log = [](const std::string& line) { std::printf("  %s\n", line.c_str()); };
    TradeResult result = runTrade(ctx, scene, identity, options);
    storeTradeTable(key, result);
    table = result.points;
  }
  const TradePoint* pick = opt.maxError >= 0 ? fastestWithin(*table, opt.metric, opt.maxError)
                                             : mostAccurateWithin(*table, opt.metric, opt.budgetMs);
  if (!pick) {
    const TradePoint* best = opt.maxError >= 0 ? mostAccurateWithin(*table, opt.metric, 1e300)
                                               : fastestWithin(*table, opt.metric, 1e300);
    std::string bound = opt.maxError >= 0 ? "--max-error " + std::to_string(opt.maxError)
                                          : "--budget-ms " + std::to_string(opt.budgetMs);
    fail(ErrorKind::Input, scene.file + ": " + bound + ": no measured setting meets it (" +
                               (best ? "closest: '" + best->label + "', " + opt.metric + " " +
                                           std::to_string(metricValue(best->error, opt.metric)) + ", " +
                                           std::to_string(best->dispatchMs) + " ms"
                                     : "the table is empty") +
                               "); see `vkmarch trade`");
  }
  applyTradePoint(*pick, scene, settings);
  double value = metricValue(pick->error, opt.metric);
  std::printf("%s: chose '%s': measured %s %.5g and %.2f ms at %ux%u%s\n",
              opt.maxError >= 0 ? ("--max-error " + std::to_string(opt.maxError)).c_str()
                                : ("--budget-ms " + std::to_string(opt.budgetMs)).c_str(),
              pick->label.c_str(), opt.metric.c_str(), value, pick->dispatchMs, w, h,
              measured ? " (just measured)" : " (trade table from the cache)");
  return {{"setting", pick->label}, {"preset", pick->preset},     {"knobs", pick->knobs},
          {"metric", opt.metric},   {"measured_error", value},    {"measured_ms", pick->dispatchMs},
          {"measured_at", std::to_string(w) + "x" + std::to_string(h)},
          {"max_error", opt.maxError >= 0 ? nlohmann::json(opt.maxError) : nlohmann::json()},
          {"budget_ms", opt.budgetMs >= 0 ? nlohmann::json(opt.budgetMs) : nlohmann::json()},
          {"table", measured ? "measured" : "cached"}};
}

std::string stepImagePath(const RenderOptions& opt) {
  if (!opt.aovOutput.empty()) return opt.aovOutput;
  std::filesystem::path out(opt.output);
  return (out.parent_path() / (out.stem().string() + "_steps.png")).string();
}

int runRender(const RenderOptions& opt) {
  Stopwatch total;
  // Everything that can be checked before any work is checked first: no file is left behind.
  checkOutputPath(opt.output);
  if (!opt.stats.empty() && opt.stats != "-") checkStatsPath(opt.stats);
  if (!opt.aov.empty()) checkOutputPath(stepImagePath(opt));

  Stopwatch loadWatch;
  SceneDesc scene = opt.scene.empty() ? defaultScene() : loadScene(opt.scene);
  opt.common.applyTo(scene);
  double loadMs = loadWatch.ms();
  if (!opt.aov.empty() && scene.sdfObjects.empty())
    fail(ErrorKind::Input, scene.file + ": --aov steps: the scene has no SDF objects, so nothing is sphere-traced");

  Context ctx(opt.common.contextOptions());
  RenderSettings settings = opt.common.renderSettings();
  nlohmann::json choice;
  if (opt.maxError >= 0 || opt.budgetMs >= 0) choice = chooseSetting(opt, ctx, scene, settings);
  // Step counts are a shader variant of their own: only when asked for.
  settings.sdfStats = !scene.sdfObjects.empty() && (!opt.stats.empty() || !opt.aov.empty());
  Renderer renderer(ctx, scene, settings);
  double toFirstDispatchMs = total.ms();  // start-up: load, device, compile, pipeline, JIT, upload
  FrameStats frame;
  RenderedImage image = renderer.render(&frame);

  Stopwatch encodeWatch;
  writeImage(opt.output, image);
  double encodeMs = encodeWatch.ms();
  if (!opt.aov.empty()) {
    std::string path = stepImagePath(opt);
    bool labelled = false;
    float top = writeStepImage(path, image, &labelled);
    if (top > 0)
      std::printf("wrote %s: sphere-tracing steps per pixel, colour bar 0 to %g%s\n", path.c_str(), double(top),
                  labelled ? "" : " (no font found for the bar's numbers)");
    else
      std::printf("wrote %s: sphere-tracing steps per pixel (raw counts)\n", path.c_str());
  }
  if (settings.sdfStats)
    std::printf("sdf: %.1f steps per march (max %u), %llu marches, %llu at the step limit\n", frame.sdf.meanSteps(),
                frame.sdf.maxSteps, static_cast<unsigned long long>(frame.sdf.marches),
                static_cast<unsigned long long>(frame.sdf.stepLimitHits));
  if (frame.nonFiniteSamples)
    std::fprintf(stderr, "vkmarch: warning: %llu sample(s) were NaN or Inf and were written as 0\n",
                 static_cast<unsigned long long>(frame.nonFiniteSamples));
  std::printf("wrote %s (%ux%u, %u spp, %s) in %.0f ms on %s\n", opt.output.c_str(), image.width, image.height,
              renderer.samplesPerPixel(), settings.precision == Precision::Double ? "double" : "float", total.ms(),
              ctx.info().name.c_str());
  if (!opt.stats.empty()) {
    RenderReport report{scene.file, ctx.info(), renderer.setupStats(), frame, renderer.width(), renderer.height(),
                        renderer.samplesPerPixel(), loadMs, encodeMs, total.ms(), toFirstDispatchMs, choice};
    writeStatsJson(opt.stats, renderStatsJson(report));
  }
  return validationExitCode(ctx);
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand("render", "render a scene to an image (the built-in default scene without one)");
  sub->add_option("scene", opt->scene, "scene JSON file (see scenes/README.md)");
  sub->add_option("-o,--output", opt->output, "output image: .exr .hdr .pfm (linear float) or .png .jpg (sRGB)")
      ->capture_default_str();
  sub->add_option("--stats", opt->stats, "write timings and ray counts as JSON to this file (- for stdout)");
  sub->add_option("--aov", opt->aov, "steps: also write the sphere-tracing steps per pixel (a heat map with a colour bar)")
      ->check(CLI::IsMember({"steps"}));
  sub->add_option("--aov-output", opt->aovOutput,
                  "where --aov writes (default OUTPUT_steps.png; .exr/.hdr/.pfm: the raw counts)");
  auto* maxError = sub->add_option("--max-error", opt->maxError,
                                   "render with the fastest measured setting whose error (--metric) is at most this "
                                   "(from the scene's trade table; measured first when there is none)")
                       ->check(CLI::NonNegativeNumber);
  sub->add_option("--budget-ms", opt->budgetMs, "render with the most accurate measured setting within this dispatch time")
      ->check(CLI::NonNegativeNumber)
      ->excludes(maxError);
  sub->add_option("--metric", opt->metric, "the error --max-error and --budget-ms go by")
      ->check(CLI::IsMember(errorMetricNames()))
      ->capture_default_str();
  opt->common.add(*sub);
  return [opt] { return runRender(*opt); };
}

}  // namespace vkm::cli
