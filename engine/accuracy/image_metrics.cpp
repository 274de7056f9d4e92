#include "accuracy/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "io/image_library.h"

namespace vkm {
namespace {

FloatImage floatImage(const RenderedImage& image) {
  FloatImage f(int(image.width), int(image.height), 3);
  f.values = image.rgb;
  return f;
}

void checkSizes(const RenderedImage& test, const RenderedImage& reference) {
  if (test.width != reference.width || test.height != reference.height)
    fail(ErrorKind::Input, "the images differ in size: " + std::to_string(test.width) + "x" +
                               std::to_string(test.height) + " against the reference's " +
                               std::to_string(reference.width) + "x" + std::to_string(reference.height));
}

}  // namespace

std::vector<float> pixelErrors(const RenderedImage& test, const RenderedImage& reference) {
  checkSizes(test, reference);
  size_t pixels = size_t(test.width) * test.height;
  std::vector<float> e(pixels);
  for (size_t p = 0; p < pixels; ++p) {
    float m = 0;
    for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(test.rgb[3 * p + c] - reference.rgb[3 * p + c]));
    e[p] = m;
  }
  return e;
}

ImageMetrics compareImages(const RenderedImage& test, const RenderedImage& reference) {
  std::vector<float> errors = pixelErrors(test, reference);
  ImageMetrics m;
  m.pixels = errors.size();
  if (m.pixels == 0) return m;
  double squared = 0, relative = 0, absolute = 0;
  for (size_t i = 0; i < test.rgb.size(); ++i) {
    double r = double(reference.rgb[i]), d = double(test.rgb[i]) - r;
    squared += d * d;
    relative += d * d / (r * r + 0.01);
    absolute += std::abs(d);
    m.maxAbs = std::max(m.maxAbs, std::abs(d));
  }
  double n = double(test.rgb.size());
  m.rmse = std::sqrt(squared / n);
  m.psnr = squared > 0 ? 10.0 * std::log10(n / squared) : std::numeric_limits<double>::infinity();
  m.relMse = relative / n;
  m.meanAbs = absolute / n;
  uint64_t a = 0, b = 0, c = 0;
  for (float e : errors) {
    a += e > 1e-3f;
    b += e > 1e-2f;
    c += e > 1e-1f;
  }
  m.over1e3 = double(a) / double(m.pixels);
  m.over1e2 = double(b) / double(m.pixels);
  m.over1e1 = double(c) / double(m.pixels);
  // The 99.9th percentile: the value below which 99.9 % of the pixels' errors lie.
  size_t k = std::min(errors.size() - 1, size_t(std::ceil(0.999 * double(errors.size()))) - 1);
  std::nth_element(errors.begin(), errors.begin() + std::ptrdiff_t(k), errors.end());
  m.p999 = double(errors[k]);
  // Yee et al.'s perceptual comparison as OpenImageIO implements it (100 cd/m^2, 45 degree view).
  int64_t failed = imageLibrary().perceptibleDifferences(floatImage(test), floatImage(reference));
  m.yee = double(std::max<int64_t>(failed, 0)) / double(m.pixels);
  return m;
}

HeatMap errorHeatMap(const std::vector<float>& errors, uint32_t width, uint32_t height) {
  float top = errors.empty() ? 1.0f : *std::max_element(errors.begin(), errors.end());
  float high = std::pow(10.0f, std::max(-3.0f, std::ceil(std::log10(std::max(top, 1e-30f)))));
  return drawHeatMap(errors, width, height, {1e-4f, high, true, "|error|"});
}

std::vector<Region> worstRegions(const std::vector<float>& errors, uint32_t width, uint32_t height, uint32_t size,
                                 uint32_t count) {
  size = std::max(1u, std::min({size, width, height}));
  // Summed squared error of every window on a grid of half-window steps.
  std::vector<Region> candidates;
  uint32_t stride = std::max(1u, size / 2);
  for (uint32_t y = 0; y + size <= height; y += stride)
    for (uint32_t x = 0; x + size <= width; x += stride) {
      double sum = 0;
      for (uint32_t j = 0; j < size; ++j)
        for (uint32_t i = 0; i < size; ++i) {
          double e = double(errors[size_t(y + j) * width + x + i]);
          sum += e * e;
        }
      candidates.push_back({x, y, size, sum});
    }
  std::sort(candidates.begin(), candidates.end(),
            [](const Region& a, const Region& b) { return a.squaredError > b.squaredError; });
  std::vector<Region> chosen;
  for (const Region& c : candidates) {
    if (chosen.size() == count) break;
    bool overlaps = std::any_of(chosen.begin(), chosen.end(), [&](const Region& r) {
      return c.x < r.x + r.size && r.x < c.x + c.size && c.y < r.y + r.size && r.y < c.y + c.size;
    });
    if (!overlaps) chosen.push_back(c);
  }
  return chosen;
}

const std::vector<std::string>& errorMetricNames() {
  static const std::vector<std::string> names{"rmse", "relmse", "mae", "max", "p999", "yee"};
  return names;
}

double metricValue(const ImageMetrics& m, const std::string& name) {
  if (name == "rmse") return m.rmse;
  if (name == "relmse") return m.relMse;
  if (name == "mae") return m.meanAbs;
  if (name == "max") return m.maxAbs;
  if (name == "p999") return m.p999;
  if (name == "yee") return m.yee;
  fail(ErrorKind::Input, "unknown error metric '" + name + "' (rmse, relmse, mae, max, p999, yee)");
}

}  // namespace vkm
