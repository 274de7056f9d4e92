#pragma once
// io/image_library.h's interface on OpenImageIO: the only code that includes it, built as the
// module libvkmarch_image_io.so.
#include <OpenImageIO/imagebuf.h>

#include <string>

#include "io/image_library.h"

namespace vkm::oiio {

class OiioImageLibrary final : public ImageLibrary {
 public:
  std::string readLinear(const std::string& file, std::span<const unsigned char> encoded,
                         const ImageReadLimits& limits, FloatImage& out) const override;
  std::string readSize(const std::string& file, int& width, int& height) const override;
  std::string write(const std::string& path, const FloatImage& image, const ImageFileSpec& spec,
                    const std::function<void()>& created) const override;

  std::string linearToSrgb(FloatImage& image, int alphaChannel) const override;
  std::string srgbToLinear(FloatImage& image) const override;
  std::string resize(const FloatImage& image, int width, int height, FloatImage& out) const override;
  bool drawText(FloatImage& image, int x, int y, const std::string& text, int size,
                const std::array<float, 3>& colour) const override;
  std::string colourMap(const FloatImage& field, const std::string& map, FloatImage& out) const override;
  int64_t perceptibleDifferences(const FloatImage& test, const FloatImage& reference) const override;
};

// A FloatImage's values seen as an ImageBuf (no copy; the image must outlive it).
OIIO::ImageBuf wrap(const FloatImage& image, int alphaChannel = -1);
// An ImageBuf's pixels as floats; its error where they cannot be read.
std::string unwrap(const OIIO::ImageBuf& buffer, FloatImage& out);
// The library's error text on one line ("" where there is none).
std::string oneLine(std::string text);

}  // namespace vkm::oiio
