// OpenImageIO's image algorithms on FloatImages: colour encoding, scaling, text, colour maps and
// Yee's perceptual comparison.
#include <OpenImageIO/imagebufalgo.h>

#include <exception>

#include "image_module/oiio_image_library.h"

namespace vkm::oiio {

OIIO::ImageBuf wrap(const FloatImage& image, int alphaChannel) {
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
  spec.alpha_channel = alphaChannel;
  return OIIO::ImageBuf(spec, const_cast<float*>(image.values.data()));
}

std::string unwrap(const OIIO::ImageBuf& buffer, FloatImage& out) {
  const OIIO::ImageSpec& spec = buffer.spec();
  FloatImage image(spec.width, spec.height, spec.nchannels);
  OIIO::ROI roi(spec.x, spec.x + spec.width, spec.y, spec.y + spec.height, 0, 1, 0, spec.nchannels);
  if (!buffer.get_pixels(roi, OIIO::TypeDesc::FLOAT, image.values.data())) return oneLine(buffer.geterror());
  out = std::move(image);
  return "";
}

std::string OiioImageLibrary::linearToSrgb(FloatImage& image, int alphaChannel) const try {
  OIIO::ImageBuf encoded;
  if (!OIIO::ImageBufAlgo::colorconvert(encoded, wrap(image, alphaChannel), "linear", "sRGB", alphaChannel >= 0))
    return "sRGB conversion failed: " + oneLine(encoded.geterror());
  return unwrap(encoded, image);
} catch (const std::exception& e) {
  return e.what();
}

std::string OiioImageLibrary::srgbToLinear(FloatImage& image) const try {
  OIIO::ImageBuf linear;
  if (!OIIO::ImageBufAlgo::colorconvert(linear, wrap(image), "sRGB", "linear"))
    return "sRGB decoding failed: " + oneLine(linear.geterror());
  return unwrap(linear, image);
} catch (const std::exception& e) {
  return e.what();
}

std::string OiioImageLibrary::resize(const FloatImage& image, int width, int height, FloatImage& out) const try {
  OIIO::ImageBuf scaled =
      OIIO::ImageBufAlgo::resize(wrap(image), "", 0.0f, OIIO::ROI(0, width, 0, height, 0, 1, 0, image.channels));
  if (scaled.has_error()) return oneLine(scaled.geterror());
  return unwrap(scaled, out);
} catch (const std::exception& e) {
  return e.what();
}

bool OiioImageLibrary::drawText(FloatImage& image, int x, int y, const std::string& text, int size,
                                const std::array<float, 3>& colour) const try {
  OIIO::ImageBuf target = wrap(image);
  bool drawn = OIIO::ImageBufAlgo::render_text(target, x, y, text, size, "DejaVuSans",
                                               OIIO::cspan<float>(colour.data(), 3));
  (void)target.geterror();  // a missing font is the false return, not an error to keep
  return drawn;
} catch (const std::exception&) {
  return false;
}

std::string OiioImageLibrary::colourMap(const FloatImage& field, const std::string& map, FloatImage& out) const try {
  OIIO::ImageBuf display = OIIO::ImageBufAlgo::color_map(wrap(field), 0, map);
  if (display.has_error()) return "colour map: " + oneLine(display.geterror());
  return unwrap(display, out);
} catch (const std::exception& e) {
  return e.what();
}

int64_t OiioImageLibrary::perceptibleDifferences(const FloatImage& test, const FloatImage& reference) const try {
  OIIO::ImageBufAlgo::CompareResults yee;
  return OIIO::ImageBufAlgo::compare_Yee(wrap(test), wrap(reference), yee, 100.0f, 45.0f);
} catch (const std::exception&) {
  return -1;
}

}  // namespace vkm::oiio
