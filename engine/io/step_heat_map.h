#pragma once
// The `--aov steps` image: sphere-tracing steps per pixel as a heat map (OpenImageIO's "turbo"
// colour map) with a colour bar and its scale to the right of the image.
#include <string>

#include "render/render_types.h"

namespace vkm {

struct HeatMap {
  RenderedImage image;   // linear RGB, the image and the colour bar
  float scaleMax = 0;    // steps at the top of the bar (the most steps of a pixel, rounded up)
  bool labelled = false; // false when no font was found for the bar's numbers
};

// From RenderedImage::sdfSteps (steps per pixel and sample).
HeatMap stepHeatMap(const RenderedImage& rendered);

// Writes the steps of `rendered`: a heat map for .png/.jpg, the raw counts (grey) for .exr/.hdr/.pfm.
// Returns the scale's top for the heat map (0 for raw counts).
float writeStepImage(const std::string& path, const RenderedImage& rendered, bool* labelled = nullptr);

}  // namespace vkm
