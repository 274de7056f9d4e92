// --max-error and --budget-ms (render, batch): a setting chosen from the scene's trade table.
#include <cstdio>

#include "accuracy/trade.h"
#include "accuracy/trade_table.h"
#include "cli/commands.h"
#include "core/error.h"
#include "scene/scene_loader.h"

namespace vkm::cli {

// --max-error / --budget-ms: picks a setting from the scene's trade table (measuring one first
// when there is none for this scene, size and device), applies it, and says what it chose.
nlohmann::json chooseSetting(const SettingChoice& opt, const Context& ctx, SceneDesc& scene, RenderSettings& settings,
                             TradePoint* picked) {
  // The table is measured at the render's own size when that is small, else at the reduced size
  // `vkmarch trade` uses (the error bound is then an estimate for the full size).
  uint32_t w = settings.width ? settings.width : scene.width, h = settings.height ? settings.height : scene.height;
  if (w > 320) defaultTradeSize(scene, w, h);
  std::string identity = sceneIdentity(opt.scenePath, opt.overrides);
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
  if (picked) *picked = *pick;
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


}  // namespace vkm::cli
