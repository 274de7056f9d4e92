#include "core/image.h"

#include <algorithm>

namespace vkm {
namespace {

// Rows [y0, y0 + h) of columns [x0, x0 + w) of a plane of `channels` values a pixel.
template <typename T>
std::vector<T> cropPlane(const std::vector<T>& plane, uint32_t width, size_t channels, uint32_t x0, uint32_t y0,
                         uint32_t w, uint32_t h) {
  if (plane.empty()) return {};
  std::vector<T> out(size_t(w) * h * channels);
  for (uint32_t y = 0; y < h; ++y)
    std::copy_n(&plane[((size_t(y0) + y) * width + x0) * channels], size_t(w) * channels, &out[size_t(y) * w * channels]);
  return out;
}

}  // namespace

RenderedImage cropImage(const RenderedImage& image, uint32_t x0, uint32_t y0, uint32_t w, uint32_t h) {
  RenderedImage out;
  out.width = w;
  out.height = h;
  const uint32_t W = image.width;
  out.rgb = cropPlane(image.rgb, W, 3, x0, y0, w, h);
  out.sdfSteps = cropPlane(image.sdfSteps, W, 1, x0, y0, w, h);
  const AovImage& a = image.aovs;
  out.aovs.position = cropPlane(a.position, W, 3, x0, y0, w, h);
  out.aovs.normal = cropPlane(a.normal, W, 3, x0, y0, w, h);
  out.aovs.depth = cropPlane(a.depth, W, 1, x0, y0, w, h);
  out.aovs.albedo = cropPlane(a.albedo, W, 3, x0, y0, w, h);
  out.aovs.id = cropPlane(a.id, W, 1, x0, y0, w, h);
  out.aovs.alpha = cropPlane(a.alpha, W, 1, x0, y0, w, h);
  out.idNames = image.idNames;
  return out;
}

}  // namespace vkm
