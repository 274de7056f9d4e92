#pragma once
// The `--aov steps` image: sphere-tracing steps per pixel as a heat map (OpenImageIO's "turbo"
// colour map) with a colour bar and its scale to the right of the image.
#include <string>

#include "io/heat_map.h"
#include "core/image.h"

namespace vkm {

// From RenderedImage::sdfSteps (steps per pixel and sample); the bar's top is the most steps of a
// pixel, rounded up to 1, 2 or 5 times a power of ten.
HeatMap stepHeatMap(const RenderedImage& rendered);

// Writes the steps of `rendered`: a heat map for .png/.jpg, the raw counts (grey) for .exr/.hdr/.pfm.
// Returns the scale's top for the heat map (0 for raw counts).
float writeStepImage(const std::string& path, const RenderedImage& rendered, bool* labelled = nullptr);

}  // namespace vkm
