#include "io/heat_map.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.h"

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
bool drawLabels(OIIO::ImageBuf& display, const std::vector<float>& ticks, Position&& position, const std::string& title,
                const LabelPlaces& at) {
  const float white[3] = {1, 1, 1};
  for (float t : ticks) {
    int y = at.barBottom - 1 - int(position(t) * float(at.barBottom - 1 - at.barTop)) + at.fontSize / 3;
    if (!OIIO::ImageBufAlgo::render_text(display, at.textX, y, label(t), at.fontSize, "DejaVuSans", white)) return false;
  }
  return title.empty() ||
         OIIO::ImageBufAlgo::render_text(display, at.barX, at.margin + at.fontSize, title, at.fontSize, "DejaVuSans", white);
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
  OIIO::ImageBuf field(OIIO::ImageSpec(total, h, 1, OIIO::TypeDesc::FLOAT));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float v = position(values[size_t(y) * width + size_t(x)]);
      field.setpixel(x, y, &v);
    }
  const int barTop = margin + titleHeight, barBottom = std::max(barTop + 2, h - margin);
  for (int y = barTop; y < std::min(barBottom, h); ++y) {
    float v = 1.0f - float(y - barTop) / float(barBottom - 1 - barTop);
    for (int x = w + gap; x < w + gap + barWidth; ++x) field.setpixel(x, y, &v);
  }
  OIIO::ImageBuf display = OIIO::ImageBufAlgo::color_map(field, 0, "turbo");
  if (display.has_error()) fail(ErrorKind::Internal, "colour map: " + display.geterror());
  // Outside the image and the bar: black.
  const float black[3] = {0, 0, 0};
  OIIO::ImageBufAlgo::fill(display, black, OIIO::ROI(w, w + gap, 0, h));
  OIIO::ImageBufAlgo::fill(display, black, OIIO::ROI(w + gap + barWidth, total, 0, h));
  OIIO::ImageBufAlgo::fill(display, black, OIIO::ROI(w + gap, w + gap + barWidth, 0, std::min(barTop, h)));
  if (barBottom < h) OIIO::ImageBufAlgo::fill(display, black, OIIO::ROI(w + gap, w + gap + barWidth, barBottom, h));

  // Only where the image is tall enough for text: OIIO asserts on text outside the image.
  HeatMap map;
  map.labelled = h >= 6 * fontSize &&
                 drawLabels(display, scaleTicks(scale, logScale), position, scale.title,
                            {w + gap, w + gap + barWidth + gap / 2, barTop, barBottom, margin, fontSize});
  (void)display.geterror();  // a missing font leaves the bar without numbers: not an error

  OIIO::ImageBuf linear;
  if (!OIIO::ImageBufAlgo::colorconvert(linear, display, "sRGB", "linear"))
    fail(ErrorKind::Internal, "heat map colour conversion: " + linear.geterror());
  map.image.width = uint32_t(total);
  map.image.height = height;
  map.image.rgb.resize(size_t(total) * height * 3);
  linear.get_pixels(OIIO::ROI(0, total, 0, h, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, map.image.rgb.data());
  return map;
}

}  // namespace vkm
