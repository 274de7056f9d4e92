#pragma once
// Interleaved float samples: what passes between the engine and the image library
// (io/image_library.h), and what the engine composes pictures in (heat maps, contact sheets).
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace vkm {

// Row-major from the top-left, `channels` floats a pixel.
struct FloatImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> values;

  FloatImage() = default;
  FloatImage(int w, int h, int c, float fill = 0.0f)
      : width(w), height(h), channels(c), values(size_t(std::max(w, 0)) * size_t(std::max(h, 0)) * size_t(std::max(c, 0)), fill) {}
  size_t pixels() const { return size_t(width) * size_t(height); }
  float* at(int x, int y) { return values.data() + (size_t(y) * size_t(width) + size_t(x)) * size_t(channels); }
  const float* at(int x, int y) const { return values.data() + (size_t(y) * size_t(width) + size_t(x)) * size_t(channels); }
};

// Sets the pixels of [x0, x1) x [y0, y1) (clipped to the image) to `colour`'s first channels.
void fillRegion(FloatImage& image, int x0, int x1, int y0, int y1, const std::array<float, 4>& colour);
// Copies `source` with its top-left at (x, y), clipped to `target`; both have the same channels.
void pasteImage(FloatImage& target, int x, int y, const FloatImage& source);

}  // namespace vkm
