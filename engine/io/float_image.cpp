#include "io/float_image.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace vkm {

void fillRegion(FloatImage& image, int x0, int x1, int y0, int y1, const std::array<float, 4>& colour) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, image.width), y1 = std::min(y1, image.height);
  const int channels = std::min(image.channels, 4);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) std::copy_n(colour.begin(), channels, image.at(x, y));
}

void pasteImage(FloatImage& target, int x, int y, const FloatImage& source) {
  if (source.channels != target.channels)
    fail(ErrorKind::Internal, "pasteImage: " + std::to_string(source.channels) + " channels into " +
                                  std::to_string(target.channels));
  const int x0 = std::max(x, 0), x1 = std::min(x + source.width, target.width);
  if (x1 <= x0) return;
  for (int ty = std::max(y, 0); ty < std::min(y + source.height, target.height); ++ty)
    std::copy_n(source.at(x0 - x, ty - y), size_t(x1 - x0) * size_t(source.channels), target.at(x0, ty));
}

}  // namespace vkm
