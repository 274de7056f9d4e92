#include "io/heat_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.h"
#include "io/image_library.h"

namespace vkm {
namespace {

std::string label(float v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", double(v));
  return text;
}

// The scale's ticks: bottom, middle and top (linear), or each decade (logarithmic).
std::vector<float> scaleTicks(const HeatMapScale& scale, bool logScale) {
  if (!logScale) return {scale.low, 0.5f * (scale.low + scale.high), scale.high};
  std::vector<float> ticks;
  for (float e = std::ceil(std::log10(scale.low)); e <= std::floor(std::log10(scale.high)) + 1e-3f; ++e)
    ticks.push_back(std::pow(10.0f, e));
  return ticks;
}

// Where the bar's text goes, in pixels.
struct LabelPlaces {
  int barX, textX, barTop, barBottom, margin, fontSize;
};

// Each tick's number beside the bar at its height (`position`: a value's place on the bar, 0 to
// 1), then the title above; false where text could not be drawn (no font).
template <typename Position>
bool drawLabels(FloatImage& display, const std::vector<float>& ticks, Position&& position, const std::string& title,
                const LabelPlaces& at) {
  const ImageLibrary& library = imageLibrary();
  const std::array<float, 3> white{1, 1, 1};
  for (float t : ticks) {
    int y = at.barBottom - 1 - int(position(t) * float(at.barBottom - 1 - at.barTop)) + at.fontSize / 3;
    if (!library.drawText(display, at.textX, y, label(t), at.fontSize, white)) return false;
  }
  return title.empty() || library.drawText(display, at.barX, at.margin + at.fontSize, title, at.fontSize, white);
}

}  // namespace

float niceCeiling(float v) {
  if (!(v > 1)) return 1;
  float p = std::pow(10.0f, std::floor(std::log10(v)));
  for (float m : {1.0f, 2.0f, 5.0f, 10.0f})
    if (m * p >= v) return m * p;
  return 10 * p;
}

HeatMap drawHeatMap(std::span<const float> values, uint32_t width, uint32_t height, const HeatMapScale& scale) {
  if (values.size() != size_t(width) * height || width == 0 || height == 0)
    fail(ErrorKind::Internal, "drawHeatMap: " + std::to_string(values.size()) + " values for a " +
                                  std::to_string(width) + "x" + std::to_string(height) + " image");
  const bool logScale = scale.logarithmic && scale.low > 0 && scale.high > scale.low;
  auto position = [&](float v) {  // where v sits on the bar, in [0, 1]
    if (!(v == v)) return 0.0f;
    float f = logScale ? (std::log10(std::max(v, scale.low)) - std::log10(scale.low)) /
                             (std::log10(scale.high) - std::log10(scale.low))
                       : (v - scale.low) / std::max(scale.high - scale.low, 1e-30f);
    return std::clamp(f, 0.0f, 1.0f);
  };
  const int w = int(width), h = int(height);
  const int fontSize = std::clamp(h / 24, 10, 28);
  const int gap = std::max(6, w / 100), barWidth = std::max(12, w / 40), labelWidth = fontSize * 4;
  const int total = w + gap + barWidth + gap + labelWidth, margin = std::min(fontSize, h / 8);
  const int titleHeight = std::min(fontSize * 2, h / 4);
  FloatImage field(total, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) *field.at(x, y) = position(values[size_t(y) * width + size_t(x)]);
  const int barTop = margin + titleHeight, barBottom = std::max(barTop + 2, h - margin);
  for (int y = barTop; y < std::min(barBottom, h); ++y) {
    float v = 1.0f - float(y - barTop) / float(barBottom - 1 - barTop);
    for (int x = w + gap; x < w + gap + barWidth; ++x) *field.at(x, y) = v;
  }
  const ImageLibrary& library = imageLibrary();
  FloatImage display;
  if (std::string error = library.colourMap(field, "turbo", display); !error.empty()) fail(ErrorKind::Internal, error);
  if (display.channels != 3 || display.width != total || display.height != h)
    fail(ErrorKind::Internal, "colour map: " + std::to_string(display.channels) + " channels back, not RGB");
  // Outside the image and the bar: black.
  const std::array<float, 4> black{0, 0, 0, 0};
  fillRegion(display, w, w + gap, 0, h, black);
  fillRegion(display, w + gap + barWidth, total, 0, h, black);
  fillRegion(display, w + gap, w + gap + barWidth, 0, std::min(barTop, h), black);
  if (barBottom < h) fillRegion(display, w + gap, w + gap + barWidth, barBottom, h, black);

  // Only where the image is tall enough for text: OIIO asserts on text outside the image.
  HeatMap map;
  map.labelled = h >= 6 * fontSize &&
                 drawLabels(display, scaleTicks(scale, logScale), position, scale.title,
                            {w + gap, w + gap + barWidth + gap / 2, barTop, barBottom, margin, fontSize});
  if (std::string error = library.srgbToLinear(display); !error.empty())
    fail(ErrorKind::Internal, "heat map colour conversion: " + error);
  map.image.width = uint32_t(total);
  map.image.height = height;
  map.image.rgb = std::move(display.values);
  return map;
}

}  // namespace vkm
