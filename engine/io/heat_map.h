#pragma once
// A scalar per pixel drawn as a heat map (OpenImageIO's "turbo" colour map) with a colour bar, its
// scale and a title to the right of the image: sphere-tracing steps, per-pixel error.
#include <cstdint>
#include <span>
#include <string>

#include "core/image.h"

namespace vkm {

struct HeatMapScale {
  float low = 0, high = 1;   // the bar's bottom and top (values outside are clamped)
  bool logarithmic = false;  // log10 between low and high (both > 0), labelled by decades
  std::string title;
};

struct HeatMap {
  RenderedImage image;    // linear RGB, the image and the colour bar
  bool labelled = false;  // false when no font was found (or the image is too small) for the numbers
};

// `values`: width x height, row-major from the top-left.
HeatMap drawHeatMap(std::span<const float> values, uint32_t width, uint32_t height, const HeatMapScale& scale);

// 1, 2 or 5 times a power of ten, at least v (and at least 1).
float niceCeiling(float v);

}  // namespace vkm
