#include "io/image_reader.h"

#include <span>

#include "core/error.h"
#include "io/image_library.h"
#include "io/png_file.h"

namespace vkm {

FloatImage readLinearImage(const std::string& file, const std::vector<unsigned char>* encoded) {
  FloatImage image;
  std::span<const unsigned char> bytes;
  if (encoded) bytes = std::span<const unsigned char>(encoded->data(), encoded->size());
  const ImageReadLimits limits{kMaxImageSide, kMaxImageBytes};
  if (readPngLinear(file, bytes, limits, image)) return image;
  std::string error = imageLibrary().readLinear(file, bytes, limits, image);
  if (!error.empty() || image.channels <= 0) fail(ErrorKind::Input, "cannot read image '" + file + "': " + error);
  return image;
}

RenderedImage readRgbImage(const std::string& file) {
  FloatImage linear = readLinearImage(file);
  const int n = linear.channels;
  const size_t order[3] = {0, size_t(n >= 3 ? 1 : 0), size_t(n >= 3 ? 2 : 0)};
  RenderedImage image;
  image.width = uint32_t(linear.width);
  image.height = uint32_t(linear.height);
  image.rgb.resize(linear.pixels() * 3);
  for (size_t p = 0; p < linear.pixels(); ++p)
    for (size_t c = 0; c < 3; ++c) image.rgb[p * 3 + c] = linear.values[p * size_t(n) + order[c]];
  return image;
}

}  // namespace vkm
