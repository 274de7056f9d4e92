#include "io/step_heat_map.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "io/image_writer.h"

namespace vkm {
namespace {

// 1, 2 or 5 times a power of ten, at least v.
float niceCeiling(float v) {
  if (!(v > 1)) return 1;
  float p = std::pow(10.0f, std::floor(std::log10(v)));
  for (float m : {1.0f, 2.0f, 5.0f, 10.0f})
    if (m * p >= v) return m * p;
  return 10 * p;
}

std::string label(float v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", double(v));
  return text;
}

}  // namespace

HeatMap stepHeatMap(const RenderedImage& rendered) {
  if (rendered.sdfSteps.size() != size_t(rendered.width) * rendered.height)
    fail(ErrorKind::Internal, "stepHeatMap: the render counted no steps");
  const int w = int(rendered.width), h = int(rendered.height);
  HeatMap map;
  map.scaleMax = niceCeiling(*std::max_element(rendered.sdfSteps.begin(), rendered.sdfSteps.end()));

  // Values in [0, 1]: the image, then the bar (top = scaleMax).
  const int fontSize = std::clamp(h / 24, 10, 28);
  const int gap = std::max(6, w / 100), barWidth = std::max(12, w / 40), labelWidth = fontSize * 4;
  const int width = w + gap + barWidth + gap + labelWidth, margin = fontSize;
  const int titleHeight = fontSize * 2;
  OIIO::ImageBuf values(OIIO::ImageSpec(width, h, 1, OIIO::TypeDesc::FLOAT));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float v = std::clamp(rendered.sdfSteps[size_t(y) * w + x] / map.scaleMax, 0.0f, 1.0f);
      values.setpixel(x, y, &v);
    }
  const int barTop = margin + titleHeight, barBottom = std::max(barTop + 1, h - margin);
  for (int y = barTop; y < barBottom; ++y) {
    float v = 1.0f - float(y - barTop) / float(barBottom - 1 - barTop);
    for (int x = w + gap; x < w + gap + barWidth; ++x) values.setpixel(x, y, &v);
  }
  OIIO::ImageBuf display = OIIO::ImageBufAlgo::color_map(values, 0, "turbo");
  if (display.has_error()) fail(ErrorKind::Internal, "colour map: " + display.geterror());
  // Outside the image and the bar: black.
  const float black[3] = {0, 0, 0};
  OIIO::ImageBufAlgo::fill(display, black, OIIO::ROI(w, w + gap, 0, h));
  OIIO::ImageBufAlgo::fill(display, black, OIIO::ROI(w + gap + barWidth, width, 0, h));
  OIIO::ImageBufAlgo::fill(display, black, OIIO::ROI(w + gap, w + gap + barWidth, 0, barTop));
  OIIO::ImageBufAlgo::fill(display, black, OIIO::ROI(w + gap, w + gap + barWidth, barBottom, h));

  // The scale: 0 at the bottom, the top value, and the middle.
  const float white[3] = {1, 1, 1};
  int textX = w + gap + barWidth + gap / 2;
  map.labelled = true;
  for (float f : {0.0f, 0.5f, 1.0f}) {
    int y = barBottom - 1 - int(f * float(barBottom - 1 - barTop)) + fontSize / 3;
    map.labelled = map.labelled && OIIO::ImageBufAlgo::render_text(display, textX, y, label(f * map.scaleMax),
                                                                    fontSize, "DejaVuSans", white);
  }
  if (map.labelled)
    map.labelled = OIIO::ImageBufAlgo::render_text(display, w + gap, margin + fontSize, "steps", fontSize,
                                                   "DejaVuSans", white);
  (void)display.geterror();  // a missing font leaves the bar without numbers: not an error

  OIIO::ImageBuf linear;
  if (!OIIO::ImageBufAlgo::colorconvert(linear, display, "sRGB", "linear"))
    fail(ErrorKind::Internal, "heat map colour conversion: " + linear.geterror());
  map.image.width = uint32_t(width);
  map.image.height = uint32_t(h);
  map.image.rgb.resize(size_t(width) * h * 3);
  linear.get_pixels(OIIO::ROI(0, width, 0, h, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, map.image.rgb.data());
  return map;
}

float writeStepImage(const std::string& path, const RenderedImage& rendered, bool* labelled) {
  if (checkOutputPath(path) == ImageEncoding::LinearFloat) {
    RenderedImage raw;
    raw.width = rendered.width;
    raw.height = rendered.height;
    raw.rgb.reserve(rendered.sdfSteps.size() * 3);
    for (float s : rendered.sdfSteps) raw.rgb.insert(raw.rgb.end(), {s, s, s});
    writeImage(path, raw);
    if (labelled) *labelled = false;
    return 0;
  }
  HeatMap map = stepHeatMap(rendered);
  writeImage(path, map.image);
  if (labelled) *labelled = map.labelled;
  return map.scaleMax;
}

}  // namespace vkm
