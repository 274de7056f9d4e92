#pragma once
// Error metrics of a test image against a reference, on linear RGB values.
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "io/heat_map.h"

namespace vkm {

struct ImageMetrics {
  uint64_t pixels = 0;
  double rmse = 0;          // sqrt of the mean squared difference over pixels and channels
  double psnr = 0;          // 10 log10(1 / MSE): peak 1 (display white); infinite for equal images
  double relMse = 0;        // mean of d^2 / (ref^2 + 0.01) over pixels and channels (Rousselle et al.)
  double meanAbs = 0;       // mean |d| over pixels and channels
  double maxAbs = 0;        // the largest |d| of any channel
  double p999 = 0;          // 99.9th percentile of the per-pixel error (largest |d| of its channels)
  double over1e3 = 0, over1e2 = 0, over1e1 = 0;  // fractions of pixels whose error exceeds 1e-3, 1e-2, 0.1
  double yee = 0;           // fraction of pixels Yee's perceptual metric (OpenImageIO) tells apart
};

// Throws Error(Input) when the sizes differ.
ImageMetrics compareImages(const RenderedImage& test, const RenderedImage& reference);

// Per pixel: the largest |test - reference| of its channels (the heat map's field).
std::vector<float> pixelErrors(const RenderedImage& test, const RenderedImage& reference);

// The per-pixel error as a heat map: log scale from 1e-4 (below which nothing shows) to the
// decade of the worst pixel, with a colour bar.
HeatMap errorHeatMap(const std::vector<float>& pixelErrors, uint32_t width, uint32_t height);

// The `count` size x size windows with the largest summed squared error, not overlapping, worst
// first (x, y of their top-left corners).
struct Region {
  uint32_t x, y, size;
  double squaredError;
};
std::vector<Region> worstRegions(const std::vector<float>& pixelErrors, uint32_t width, uint32_t height,
                                 uint32_t size, uint32_t count);

// The metric names --metric takes (errors: smaller is better) and a metric's value by name.
const std::vector<std::string>& errorMetricNames();  // rmse relmse mae max p999 yee
double metricValue(const ImageMetrics& m, const std::string& name);

}  // namespace vkm
