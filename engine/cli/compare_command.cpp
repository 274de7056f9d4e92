// `vkmarch compare TEST REFERENCE`: error metrics of an image against a reference, a heat map of
// the per-pixel error, and an exit status that says whether an error bound holds.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "accuracy/image_metrics.h"
#include "accuracy/trade_table.h"
#include "cli/commands.h"
#include "cli/number_checks.h"
#include "cli/stats_json.h"
#include "core/error.h"
#include "io/heat_map.h"
#include "io/image_reader.h"
#include "io/image_writer.h"

namespace vkm::cli {
namespace {

struct CompareOptions {
  std::string test, reference;
  std::string json, heatmap;
  double maxError = -1;  // < 0: no bound
  std::string metric = "rmse";
};

}  // namespace

namespace {

int runCompare(const CompareOptions& opt) {
  if (!opt.json.empty() && opt.json != "-") checkStatsPath(opt.json);
  if (!opt.heatmap.empty()) checkOutputPath(opt.heatmap);
  RenderedImage test = readRgbImage(opt.test), reference = readRgbImage(opt.reference);
  ImageMetrics m = compareImages(test, reference);
  std::printf("%s against %s (%ux%u, linear RGB):\n", opt.test.c_str(), opt.reference.c_str(), test.width, test.height);
  std::printf("  RMSE %.6g   PSNR %.2f dB   relMSE %.6g   MAE %.6g   max %.6g   99.9th pct %.6g\n", m.rmse, m.psnr,
              m.relMse, m.meanAbs, m.maxAbs, m.p999);
  std::printf("  pixels over 1e-3: %.4f%%   over 1e-2: %.4f%%   over 0.1: %.4f%%   Yee perceptual: %.4f%% differ\n",
              100 * m.over1e3, 100 * m.over1e2, 100 * m.over1e1, 100 * m.yee);
  if (!opt.heatmap.empty()) {
    writeImage(opt.heatmap, errorHeatMap(pixelErrors(test, reference), test.width, test.height).image);
    std::printf("wrote %s: per-pixel error (largest channel), log scale\n", opt.heatmap.c_str());
  }
  nlohmann::json j = {{"test", opt.test}, {"reference", opt.reference}, {"metrics", metricsJson(m)}};
  int status = 0;
  if (opt.maxError >= 0) {
    double value = metricValue(m, opt.metric);
    bool holds = value <= opt.maxError;
    std::printf("%s %.6g %s the bound %.6g\n", opt.metric.c_str(), value, holds ? "is within" : "EXCEEDS", opt.maxError);
    j["bound"] = {{"metric", opt.metric}, {"max_error", opt.maxError}, {"value", value}, {"holds", holds}};
    status = holds ? 0 : exitStatus(ErrorKind::BoundMissed);
  }
  if (!opt.json.empty()) writeStatsJson(opt.json, j);
  return status;
}

}  // namespace

Command addCompareCommand(CLI::App& app) {
  auto opt = std::make_shared<CompareOptions>();
  CLI::App* sub = app.add_subcommand(
      "compare", "error metrics of an image against a reference (exit 2 when --max-error does not hold)");
  sub->add_option("test", opt->test, "the image to measure (.exr for linear radiance; .png is sRGB-decoded)")->required();
  sub->add_option("reference", opt->reference, "the reference image, same size")->required();
  sub->add_option("--json", opt->json, "write the metrics as JSON (- for stdout)");
  sub->add_option("--heatmap", opt->heatmap, "write the per-pixel error as a log-scale heat map with a colour bar");
  sub->add_option("--max-error", opt->maxError, "exit 2 unless the metric is at most this")->check(nonNegativeNumber());
  sub->add_option("--metric", opt->metric, "the metric --max-error bounds")
      ->check(CLI::IsMember(errorMetricNames()))
      ->capture_default_str();
  return [opt] { return runCompare(*opt); };
}

}  // namespace vkm::cli
