#include "io/png_file.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

namespace vkm {
namespace {

struct Failure {
  char message[256] = "";
};

void onError(png_structp png, png_const_charp message) {
  auto* failure = static_cast<Failure*>(png_get_error_ptr(png));
  std::snprintf(failure->message, sizeof failure->message, "%s", message ? message : "libpng failed");
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}

struct Layout {
  int width, height, bitDepth, colourType;
  bool srgb;
};

// The header, text and rows, in a function of its own whose locals have no destructors: libpng
// reports an error by longjmp out of it.
bool encode(png_structp png, png_infop info, FILE* file, const Layout& layout, png_text* text, int textCount,
            png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_compression_level(png, 6);  // OpenImageIO's default: speed against size
  png_set_IHDR(png, info, png_uint_32(layout.width), png_uint_32(layout.height), layout.bitDepth, layout.colourType,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (layout.srgb) png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  if (textCount > 0) png_set_text(png, info, text, textCount);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

int colourTypeFor(int channels) {
  switch (channels) {
    case 1: return PNG_COLOR_TYPE_GRAY;
    case 2: return PNG_COLOR_TYPE_GRAY_ALPHA;
    case 3: return PNG_COLOR_TYPE_RGB;
    default: return PNG_COLOR_TYPE_RGB_ALPHA;
  }
}

// Rounded to nearest and clamped to [0, maxValue]; not-a-number is 0.
uint32_t quantize(float v, float maxValue) {
  return v > 0 ? uint32_t(std::min(v, 1.0f) * maxValue + 0.5f) : 0u;
}

// The samples as PNG stores them: bytes, or 16-bit big-endian.
std::vector<png_byte> storedSamples(const FloatImage& image, bool sixteen) {
  std::vector<png_byte> bytes(image.values.size() * (sixteen ? 2 : 1));
  for (size_t i = 0; i < image.values.size(); ++i) {
    if (sixteen) {
      uint32_t q = quantize(image.values[i], 65535.0f);
      bytes[2 * i] = png_byte(q >> 8);
      bytes[2 * i + 1] = png_byte(q & 0xff);
    } else {
      bytes[i] = png_byte(quantize(image.values[i], 255.0f));
    }
  }
  return bytes;
}

}  // namespace

float srgbEncode(float linear) {
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

std::string writePng(const std::string& path, const FloatImage& image, const ImageFileSpec& spec,
                     const std::function<void()>& created) {
  if (image.channels < 1 || image.channels > 4) return "PNG holds 1 to 4 channels, not " + std::to_string(image.channels);
  if (image.width < 1 || image.height < 1 || image.values.size() != image.pixels() * size_t(image.channels))
    return "the image's values do not fill it";
  if (spec.alphaChannel >= 0 && spec.alphaChannel != image.channels - 1)
    return "PNG's alpha is its last channel";
  const bool sixteen = spec.format == SampleType::UInt16;
  std::vector<png_byte> samples = storedSamples(image, sixteen);
  std::vector<png_bytep> rows(size_t(image.height));
  const size_t rowBytes = size_t(image.width) * size_t(image.channels) * (sixteen ? 2 : 1);
  for (size_t y = 0; y < rows.size(); ++y) rows[y] = samples.data() + y * rowBytes;
  bool srgb = false;
  std::vector<png_text> text;
  for (const auto& [name, value] : spec.text) {
    if (name == "oiio:ColorSpace") srgb = value == "sRGB";
    if (name.rfind("oiio:", 0) == 0 || name.empty() || name.size() > 79) continue;
    png_text t{};
    t.compression = PNG_TEXT_COMPRESSION_NONE;
    t.key = const_cast<char*>(name.c_str());
    t.text = const_cast<char*>(value.c_str());
    t.text_length = value.size();
    text.push_back(t);
  }

  FILE* file = std::fopen(path.c_str(), "wb");
  created();
  if (!file) return "cannot create the file: " + std::string(std::strerror(errno));
  Failure failure;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &failure, onError, onWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  bool ok = info && encode(png, info, file, {image.width, image.height, sixteen ? 16 : 8, colourTypeFor(image.channels), srgb},
                           text.data(), int(text.size()), rows.data());
  if (png) png_destroy_write_struct(&png, info ? &info : nullptr);
  bool closed = std::fclose(file) == 0;
  if (!ok) return failure.message[0] ? std::string(failure.message) : std::string("libpng could not start");
  if (!closed) return "cannot write the file: " + std::string(std::strerror(errno));
  return "";
}

}  // namespace vkm
