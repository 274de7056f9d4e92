#include "accuracy/trade_report.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>

#include "accuracy/pareto_plot.h"
#include "accuracy/trade_table.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/heat_map.h"
#include "io/image_writer.h"

namespace vkm {
namespace {

[[gnu::format(printf, 1, 2)]] std::string format(const char* fmt, ...) {
  char text[128];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof text, fmt, args);
  va_end(args);
  return text;
}

std::string csv(const TradeResult& r) {
  std::string s = "group,setting,preset";
  for (const Knob& k : knobTable()) s += "," + k.name;
  s += ",dispatch_ms,frame_ms,setup_ms,rays,rmse,psnr,relmse,mae,max,p999,over_1e-3,over_1e-2,over_1e-1,yee,pareto\n";
  for (const TradePoint& p : r.points) {
    s += p.group + ",\"" + p.label + "\"," + p.preset;
    for (const Knob& k : knobTable()) {
      auto it = p.knobs.find(k.name);
      s += "," + (it == p.knobs.end() ? std::string() : format("%g", it->second));
    }
    const ImageMetrics& e = p.error;
    for (double v : {p.dispatchMs, p.frameMs, p.setupMs}) s += "," + format("%.3f", v);
    s += "," + std::to_string(p.rays);
    for (double v : {e.rmse, e.psnr, e.relMse, e.meanAbs, e.maxAbs, e.p999, e.over1e3, e.over1e2, e.over1e1, e.yee})
      s += "," + format("%.6g", v);
    s += p.pareto ? ",1\n" : ",0\n";
  }
  return s;
}

// Nearest-neighbour enlargement of a region of an image, for crops a reader can see.
RenderedImage cropScaled(const RenderedImage& image, const Region& r, uint32_t scale) {
  RenderedImage out;
  out.width = r.size * scale;
  out.height = r.size * scale;
  out.rgb.resize(size_t(out.width) * out.height * 3);
  for (uint32_t y = 0; y < out.height; ++y)
    for (uint32_t x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c)
        out.rgb[(size_t(y) * out.width + x) * 3 + c] =
            image.rgb[(size_t(r.y + y / scale) * image.width + r.x + x / scale) * 3 + c];
  return out;
}

// Test | reference | error side by side, 4 pixels a gap.
RenderedImage sideBySide(const std::vector<RenderedImage>& parts) {
  RenderedImage out;
  const uint32_t gap = 4;
  for (const RenderedImage& p : parts) {
    out.width += p.width + (out.width ? gap : 0);
    out.height = std::max(out.height, p.height);
  }
  out.rgb.assign(size_t(out.width) * out.height * 3, 1.0f);
  uint32_t x0 = 0;
  for (const RenderedImage& p : parts) {
    for (uint32_t y = 0; y < p.height; ++y)
      std::copy_n(&p.rgb[size_t(y) * p.width * 3], size_t(p.width) * 3, &out.rgb[(size_t(y) * out.width + x0) * 3]);
    x0 += p.width + gap;
  }
  return out;
}

}  // namespace

std::string paretoTable(const TradeResult& r) {
  std::vector<const TradePoint*> front;
  for (const TradePoint& p : r.points)
    if (p.pareto) front.push_back(&p);
  std::sort(front.begin(), front.end(), [](auto* a, auto* b) { return a->dispatchMs < b->dispatchMs; });
  std::string s = "| setting | group | dispatch ms | RMSE | PSNR dB | relMSE | pixels > 1e-2 | rays | set-up ms |\n"
                  "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const TradePoint* p : front)
    s += "| " + p->label + " | " + p->group + " | " + format("%.2f", p->dispatchMs) + " | " +
         format("%.5f", p->error.rmse) + " | " + format("%.2f", p->error.psnr) + " | " + format("%.3g", p->error.relMse) +
         " | " + format("%.2f%%", 100 * p->error.over1e2) + " | " + std::to_string(p->rays) + " | " +
         format("%.0f", p->setupMs) + " |\n";
  return s;
}

std::string errorLevelTable(const TradeResult& r) {
  const TradePoint* own = nullptr;
  for (const TradePoint& p : r.points)
    if (p.group == "scene") own = &p;
  std::string s = "| " + r.metric + " at most | fastest setting | dispatch ms | " + r.metric + " | vs the scene's own |\n"
                  "|---:|---|---:|---:|---:|\n";
  for (double level : {0.05, 0.02, 0.01, 0.005, 0.002, 0.001}) {
    const TradePoint* p = fastestWithin(r.points, r.metric, level);
    if (!p) {
      s += "| " + format("%g", level) + " | (none measured) | | | |\n";
      continue;
    }
    double ratio = own && p->dispatchMs > 0 ? own->dispatchMs / p->dispatchMs : 0;
    std::string speed = ratio == 0 ? "" : ratio >= 1 ? format("%.2fx faster", ratio) : format("%.2fx slower", 1 / ratio);
    s += "| " + format("%g", level) + " | " + p->label + " | " + format("%.2f", p->dispatchMs) + " | " +
         format("%.5f", metricValue(p->error, r.metric)) + " | " + speed + " |\n";
  }
  return s;
}

TradeFiles writeTradeReport(const std::string& folder, const TradeResult& r) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) fail(ErrorKind::Input, folder + ": cannot create the folder: " + ec.message());
  TradeFiles files;
  auto path = [&](const std::string& name) {
    std::string p = (std::filesystem::path(folder) / name).string();
    files.written.push_back(p);
    return p;
  };
  writeFileAtomically(path("trade.csv"), csv(r));
  writeFileAtomically(path("trade.json"), tradeJson(r).dump(2) + "\n");
  writeParetoPlot(path("pareto.png"), r);
  writeImage(path("reference.exr"), r.reference);

  // The scene's own setting: its worst regions, enlarged, beside the reference and the error.
  std::vector<float> errors = pixelErrors(r.sceneImage, r.reference);
  uint32_t size = std::max(8u, std::min(r.width, r.height) / 6);
  std::vector<Region> worst = worstRegions(errors, r.width, r.height, size, 3);
  RenderedImage heat = errorHeatMap(errors, r.width, r.height).image;
  writeImage(path("error.png"), heat);
  double totalSquared = 0;
  for (float e : errors) totalSquared += double(e) * double(e);
  std::string crops;
  for (size_t i = 0; i < worst.size(); ++i) {
    const Region& g = worst[i];
    uint32_t scale = std::max(1u, 128 / g.size);
    // The heat map is wider than the image (its colour bar); the region is within the image part.
    RenderedImage strip = sideBySide({cropScaled(r.sceneImage, g, scale), cropScaled(r.reference, g, scale),
                                      cropScaled(heat, g, scale)});
    std::string name = "worst_" + std::to_string(i + 1) + ".png";
    writeImage(path(name), strip);
    crops += "![region " + std::to_string(i + 1) + "](" + name + ") pixels (" + std::to_string(g.x) + ", " +
             std::to_string(g.y) + ") to (" + std::to_string(g.x + g.size) + ", " + std::to_string(g.y + g.size) +
             "), " + format("%.1f%%", 100 * g.squaredError / std::max(totalSquared, 1e-30)) +
             " of the squared error\n\n";
  }

  std::string md = "# Speed against accuracy: " + r.scene + "\n\n";
  md += "Device: " + r.device + ". Image " + std::to_string(r.width) + "x" + std::to_string(r.height) +
        ". Every setting timed warm: its pipeline built and the driver's JIT paid before the clock starts (set-up "
        "reported apart), median of the timed frames' GPU dispatch time. Error against a double-precision reference "
        "of " + std::to_string(r.referenceSpp) + " samples a pixel, full Warn grids, depth 15, no contribution cut-off, "
        "rendered with a seed of its own (no shared sample positions)" +
        (r.referenceCached ? ", taken from the cache" : ", rendered in " + format("%.1f s", r.referenceMs * 1e-3)) +
        ". Sweep: " + std::to_string(r.points.size()) + " settings in " + format("%.0f s", r.seconds) + ".\n\n";
  md += "![Pareto plot](pareto.png)\n\n## The Pareto front (" + r.metric + ")\n\n" + paretoTable(r);
  md += "\n## The fastest setting under an error level\n\n" + errorLevelTable(r);
  md += "\n## Where the scene's own setting errs most\n\nEach strip: the scene's own setting | the reference | the "
        "error (log scale, as error.png).\n\n" + crops;
  md += "## Every setting\n\nSee trade.csv (or trade.json): knob values, milliseconds, rays and every metric.\n";
  writeFileAtomically(path("report.md"), md);
  return files;
}

}  // namespace vkm
