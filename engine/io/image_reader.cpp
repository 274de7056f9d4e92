#include "io/image_reader.h"

#include <OpenImageIO/imagebufalgo.h>

#include "core/error.h"

namespace vkm {

OIIO::ImageBuf readLinearImage(const std::string& file) {
  OIIO::ImageBuf src(file);
  if (!src.read(0, 0, true, OIIO::TypeDesc::FLOAT))
    fail(ErrorKind::Input, "cannot read image '" + file + "': " + src.geterror());
  std::string space = src.spec().get_string_attribute("oiio:ColorSpace", "");
  bool srgb = space == "sRGB" || (space.empty() && src.spec().format == OIIO::TypeDesc::UINT8);
  if (!srgb) return src;
  OIIO::ImageBuf linear;
  if (!OIIO::ImageBufAlgo::colorconvert(linear, src, "sRGB", "linear"))
    fail(ErrorKind::Input, "cannot read image '" + file + "': sRGB decoding failed: " + linear.geterror());
  return linear;
}

RenderedImage readRgbImage(const std::string& file) {
  OIIO::ImageBuf linear = readLinearImage(file);
  int n = linear.nchannels();
  int order[3] = {0, n >= 3 ? 1 : 0, n >= 3 ? 2 : 0};
  OIIO::ImageBuf rgb = OIIO::ImageBufAlgo::channels(linear, 3, order);
  if (rgb.has_error()) fail(ErrorKind::Input, "cannot read image '" + file + "': " + rgb.geterror());
  const OIIO::ROI roi = rgb.roi();
  RenderedImage image;
  image.width = uint32_t(roi.width());
  image.height = uint32_t(roi.height());
  image.rgb.resize(size_t(image.width) * image.height * 3);
  rgb.get_pixels(OIIO::ROI(roi.xbegin, roi.xend, roi.ybegin, roi.yend, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT,
                 image.rgb.data());
  return image;
}

}  // namespace vkm
