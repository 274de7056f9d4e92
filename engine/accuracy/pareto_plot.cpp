#include "accuracy/pareto_plot.h"

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "io/atomic_file.h"

namespace vkm {
namespace {

// PLplot's colour map 0 entries this plot sets.
enum Colour { kBackground = 0, kInk = 1, kKnob = 2, kCombination = 3, kPreset = 4, kScene = 5, kFront = 6 };

// The points in plot coordinates (log10 of dispatch ms and of the error) and the axes' whole decades.
struct PlotCoordinates {
  std::vector<double> ms, err;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
};

PlotCoordinates plotCoordinates(const TradeResult& result) {
  PlotCoordinates c;
  for (const TradePoint& p : result.points) {
    c.ms.push_back(std::log10(std::max(p.dispatchMs, 1e-3)));
    c.err.push_back(std::log10(std::max(metricValue(p.error, result.metric), 1e-9)));
  }
  auto [msLo, msHi] = std::minmax_element(c.ms.begin(), c.ms.end());
  auto [eLo, eHi] = std::minmax_element(c.err.begin(), c.err.end());
  // Whole decades around the data, so the log axes read cleanly.
  c.x0 = std::floor(*msLo - 0.05);
  c.x1 = std::ceil(*msHi + 0.05);
  c.y0 = std::floor(*eLo - 0.05);
  c.y1 = std::ceil(*eHi + 0.05);
  return c;
}

void setColours(plstream& pls) {
  pls.scol0(kBackground, 255, 255, 255);
  pls.scol0(kInk, 0, 0, 0);
  pls.scol0(kKnob, 150, 150, 150);
  pls.scol0(kCombination, 40, 110, 220);
  pls.scol0(kPreset, 30, 160, 60);
  pls.scol0(kScene, 220, 40, 40);
  pls.scol0(kFront, 240, 140, 0);
}

// The Pareto front's points, fastest first, drawn as a line.
std::vector<size_t> drawFront(plstream& pls, const TradeResult& result, const PlotCoordinates& c) {
  std::vector<size_t> front;
  for (size_t i = 0; i < result.points.size(); ++i)
    if (result.points[i].pareto) front.push_back(i);
  std::sort(front.begin(), front.end(), [&](size_t a, size_t b) { return c.ms[a] < c.ms[b]; });
  std::vector<double> fx, fy;
  for (size_t i : front) {
    fx.push_back(c.ms[i]);
    fy.push_back(c.err[i]);
  }
  pls.col0(kFront);
  pls.width(2);
  if (fx.size() > 1) pls.line(int(fx.size()), fx.data(), fy.data());
  pls.width(1);
  return front;
}

// Points by group: knob grey circles, combinations blue, presets green squares, scene red star.
void drawPoints(plstream& pls, const TradeResult& result, const PlotCoordinates& c) {
  auto draw = [&](const std::string& group, int colour, int symbol) {
    std::vector<double> x, y;
    for (size_t i = 0; i < result.points.size(); ++i)
      if (result.points[i].group == group) {
        x.push_back(c.ms[i]);
        y.push_back(c.err[i]);
      }
    pls.col0(colour);
    if (!x.empty()) pls.poin(int(x.size()), x.data(), y.data(), symbol);
  };
  pls.ssym(0, 1.4);
  draw("knob", kKnob, 4);
  draw("combination", kCombination, 4);
  draw("preset", kPreset, 6);
  draw("scene", kScene, 3);
}

// Labels: the scene's own setting and the presets first, then the front's points from the
// fastest; a label that would overlap one already placed is left out (the CSV names them all).
void drawLabels(plstream& pls, const TradeResult& result, const PlotCoordinates& c, const std::vector<size_t>& front) {
  pls.schr(0, 0.6);
  struct Box {
    double x, y, width;
  };
  std::vector<Box> placed;
  const double lineHeight = 0.035 * (c.y1 - c.y0), charWidth = 0.0075 * (c.x1 - c.x0);
  std::vector<size_t> order;
  auto own = [&](size_t i) { return result.points[i].group == "scene" || result.points[i].group == "preset"; };
  for (size_t i = 0; i < result.points.size(); ++i)
    if (own(i)) order.push_back(i);
  for (size_t i : front)
    if (!own(i)) order.push_back(i);
  for (size_t i : order) {
    const TradePoint& p = result.points[i];
    double x = c.ms[i] + 0.015 * (c.x1 - c.x0), y = c.err[i], width = charWidth * double(p.label.size());
    bool overlaps = std::any_of(placed.begin(), placed.end(), [&](const Box& q) {
      return x < q.x + q.width && q.x < x + width && std::abs(q.y - y) < lineHeight;
    });
    if (overlaps) continue;
    placed.push_back({x, y, width});
    pls.col0(p.group == "scene" ? kScene : p.group == "preset" ? kPreset : kInk);
    pls.ptex(x, y, 1, 0, 0, p.label.c_str());
  }
}

}  // namespace

void writeParetoPlot(const std::string& path, const TradeResult& result) {
  if (result.points.empty()) fail(ErrorKind::Internal, "writeParetoPlot: no points");
  checkWritablePath(path);
  PlotCoordinates c = plotCoordinates(result);
  std::string temp = temporaryPathFor(path);
  {
    auto pls = std::make_unique<plstream>();
    pls->sdev("pngcairo");
    pls->spause(false);  // never wait for a key at the end of the page
    pls->sfnam(temp.c_str());
    pls->spage(0, 0, 1200, 800, 0, 0);
    setColours(*pls);
    pls->init();
    pls->schr(0, 0.8);
    pls->col0(kInk);
    pls->env(c.x0, c.x1, c.y0, c.y1, 0, 30);  // 30: log x and log y axes (coordinates are log10 values)
    std::string title = result.scene + ": speed against accuracy (" + std::to_string(result.width) + "x" +
                        std::to_string(result.height) + ", " + result.device + ")";
    pls->lab("dispatch ms (median, warm)", (result.metric + " against the double reference").c_str(), title.c_str());
    std::vector<size_t> front = drawFront(*pls, result, c);
    drawPoints(*pls, result, c);
    drawLabels(*pls, result, c, front);
    pls->schr(0, 0.7);
    pls->col0(kInk);
    pls->mtex("t", -1.5, 0.98, 1.0, "grey: one knob, blue: combinations, green: presets, red: the scene's own, orange: front");
  }  // the stream's destructor finishes the file
  if (!std::filesystem::exists(temp)) {
    discardTemporary(temp);
    fail(ErrorKind::Internal, path + ": PLplot wrote no image (pngcairo driver missing?)");
  }
  commitTemporary(temp, path);
}

}  // namespace vkm
