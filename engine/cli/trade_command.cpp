// `vkmarch trade SCENE`: the speed/accuracy trade of a scene's knobs, measured, with a report.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "accuracy/pareto_plot.h"
#include "accuracy/trade_report.h"
#include "accuracy/trade_table.h"
#include "cli/device_option.h"
#include "cli/commands.h"
#include "core/threads.h"
#include "core/error.h"
#include "io/image_library.h"
#include "scene/scene_loader.h"

namespace vkm::cli {
namespace {

struct TradeCliOptions {
  std::string scene;
  std::string out;
  std::string knobs;  // comma-separated
  std::string size;   // WxH
  uint32_t frames = 5;
  uint32_t referenceSpp = 256;
  std::string metric = "rmse";
  bool noCombinations = false;
  DeviceChoice device;
  std::string replot;  // a sweep's folder: draw its pareto.png again from its trade.json
  CacheOptions cache;
  std::vector<std::string> sets;  // --set POINTER=VALUE
  uint32_t threads = 0;           // --threads
};

// --replot DIR: the plot of an earlier sweep, from its trade.json (no rendering).
int replot(const std::string& folder) {
  std::string file = (std::filesystem::path(folder) / "trade.json").string();
  std::ifstream in(file);
  if (!in) fail(ErrorKind::Input, file + ": cannot read");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    fail(ErrorKind::Input, file + ": not JSON: " + e.what());
  }
  TradeResult result;
  result.scene = j.value("scene", "");
  result.device = j.value("device", "");
  result.width = j.value("width", 0u);
  result.height = j.value("height", 0u);
  result.metric = j.value("metric", "rmse");
  result.points = tradePointsFromJson(j);
  std::string plot = (std::filesystem::path(folder) / "pareto.png").string();
  writeParetoPlot(plot, result);
  std::printf("wrote %s (%zu settings)\n", plot.c_str(), result.points.size());
  return 0;
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

int runTradeCommand(const TradeCliOptions& opt) {
  if (!opt.replot.empty()) return replot(opt.replot);
  SceneOverrides overrides = overridesFromCommandLine(opt.sets);
  SceneDesc scene = loadSceneOrDefault(opt.scene, overrides);
  std::string identity = sceneIdentity(opt.scene, overrides);
  TradeOptions options;
  options.frames = opt.frames;
  options.referenceSpp = opt.referenceSpp;
  options.metric = opt.metric;
  options.knobs = splitList(opt.knobs);
  for (const std::string& name : options.knobs)
    if (!findKnob(name)) fail(ErrorKind::Input, "--knobs: unknown knob '" + name + "'");
  options.combinations = !opt.noCombinations;
  parseTradeSize(opt.size, scene, options.width, options.height);
  options.log = [](const std::string& line) {
    std::printf("  %s\n", line.c_str());
    std::fflush(stdout);
  };
  std::string folder = opt.out;
  if (folder.empty())
    folder = (opt.scene.empty() ? std::string("default") : std::filesystem::path(opt.scene).stem().string()) + "-trade";

  opt.cache.apply();
  setThreadCount(opt.threads);
  ContextOptions context;
  context.device = opt.device;
  context.validation = validationFromEnvironment();
  Context ctx(context);
  startLoadingImageLibrary();  // for the report's images and Yee's metric
  std::printf("trade %s at %ux%u on %s: reference %u spp in double, %u timed frames a setting\n", scene.file.c_str(),
              options.width, options.height, ctx.info().name.c_str(), options.referenceSpp, options.frames);
  TradeResult result = runTrade(ctx, scene, identity, options);
  storeTradeTable(tradeTableKey(identity, options.width, options.height, ctx.info().name, options.metric),
                  result);
  TradeFiles files = writeTradeReport(folder, result);
  std::printf("\nPareto front (%s against the reference):\n%s\n%s\n", result.metric.c_str(), paretoTable(result).c_str(),
              errorLevelTable(result).c_str());
  std::printf("%zu settings in %.0f s (reference %s); wrote", result.points.size(), result.seconds,
              result.referenceCached ? "from the cache" : "rendered");
  for (const std::string& f : files.written) std::printf(" %s", f.c_str());
  std::printf("\n");
  return validationExitCode(ctx);
}

}  // namespace

void parseTradeSize(const std::string& text, const SceneDesc& scene, uint32_t& width, uint32_t& height) {
  if (text.empty()) {
    defaultTradeSize(scene, width, height);
    return;
  }
  unsigned w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%u%c%u%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') || w == 0 || h == 0 ||
      w > 8192 || h > 8192)
    fail(ErrorKind::Input, "--size: expected WxH with sides from 1 to 8192, got '" + text + "'");
  width = w;
  height = h;
}

Command addTradeCommand(CLI::App& app) {
  auto opt = std::make_shared<TradeCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "trade", "measure the speed/accuracy trade of a scene's knobs against a double reference; write a report");
  sub->add_option("scene", opt->scene, "scene JSON file (the built-in default scene without one)");
  sub->add_option("--out", opt->out, "folder for trade.csv, trade.json, pareto.png, report.md (default SCENE-trade)");
  sub->add_option("--knobs", opt->knobs,
                  "comma-separated knobs to sweep (default: every knob the scene uses): spp, max-depth, "
                  "min-contribution, warn-samples, sdf-max-steps, sdf-threshold, sdf-relaxation, light-cutoff, precision");
  sub->add_option("--size", opt->size, "WxH of the sweep's images (default: the scene's aspect, at most 320 wide)");
  sub->add_option("--frames", opt->frames, "timed frames a setting (median)")->check(CLI::Range(1u, 1000u))->capture_default_str();
  sub->add_option("--reference-spp", opt->referenceSpp, "samples a pixel of the double reference")
      ->check(CLI::Range(1u, 65536u))
      ->capture_default_str();
  sub->add_option("--metric", opt->metric, "the error the front and the picks minimise")
      ->check(CLI::IsMember(errorMetricNames()))
      ->capture_default_str();
  sub->add_flag("--no-combinations", opt->noCombinations, "one knob at a time and the presets only");
  addDeviceOption(*sub, opt->device, "auto, cpu or a device index");
  sub->add_option("--replot", opt->replot, "draw an earlier sweep's pareto.png again from its trade.json, render nothing");
  opt->cache.add(*sub);
  addSetOption(*sub, opt->sets);
  addThreadsOption(*sub, opt->threads);
  return [opt] { return runTradeCommand(*opt); };
}

}  // namespace vkm::cli
