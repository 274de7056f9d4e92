#include "io/png_file.h"

#include <png.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core/threads.h"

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
  parallelFor(image.values.size(), [&](size_t i) {
    if (sixteen) {
      uint32_t q = quantize(image.values[i], 65535.0f);
      bytes[2 * i] = png_byte(q >> 8);
      bytes[2 * i + 1] = png_byte(q & 0xff);
    } else {
      bytes[i] = png_byte(quantize(image.values[i], 255.0f));
    }
  }, 65536);
  return bytes;
}

// Where a PNG's bytes come from: a file, or memory (an image inside a model file).
struct PngSource {
  FILE* file = nullptr;
  std::span<const unsigned char> bytes;
  size_t offset = 0;
};

void readFromMemory(png_structp png, png_bytep out, png_size_t count) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (count > source->bytes.size() - source->offset) png_error(png, "the image's bytes end early");
  std::memcpy(out, source->bytes.data() + source->offset, count);
  source->offset += count;
}

// The header: true for what readPngLinear takes (an 8-bit sRGB image without alpha), with the
// transforms to 8-bit grey or RGB samples set; locals without destructors, as libpng may longjmp.
bool readHeader(png_structp png, png_infop info, PngSource& source, const ImageReadLimits& limits, int& width,
                int& height, int& channels) {
  if (setjmp(png_jmpbuf(png))) return false;
  if (source.file) png_init_io(png, source.file);
  else png_set_read_fn(png, &source, readFromMemory);
  png_read_info(png, info);
  png_uint_32 w = 0, h = 0;
  int depth = 0, colourType = 0, interlace = 0;
  png_get_IHDR(png, info, &w, &h, &depth, &colourType, &interlace, nullptr, nullptr);
  if (depth > 8 || (colourType & PNG_COLOR_MASK_ALPHA) || png_get_valid(png, info, PNG_INFO_tRNS) ||
      png_get_valid(png, info, PNG_INFO_iCCP) ||
      (png_get_valid(png, info, PNG_INFO_gAMA) && !png_get_valid(png, info, PNG_INFO_sRGB)))
    return false;
  channels = (colourType & PNG_COLOR_MASK_COLOR) ? 3 : 1;
  if (w == 0 || h == 0 || w > png_uint_32(limits.maxSide) || h > png_uint_32(limits.maxSide) ||
      uint64_t(w) * h * uint64_t(channels) * 4 > limits.maxFloatBytes)
    return false;
  width = int(w);
  height = int(h);
  png_set_expand(png);  // palette to RGB, grey of 1, 2 or 4 bits to 8
  if (interlace != PNG_INTERLACE_NONE) png_set_interlace_handling(png);
  png_read_update_info(png, info);
  return png_get_rowbytes(png, info) == size_t(width) * size_t(channels);
}

bool readRows(png_structp png, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

// Linear values of the 256 sRGB-encoded 8-bit levels (IEC 61966-2-1): the exact curve in float
// (OpenImageIO's decoding, a fast pow, is within 2e-5 of it).
const std::array<float, 256>& srgbLevels() {
  static const std::array<float, 256> levels = [] {
    std::array<float, 256> l{};
    for (int i = 0; i < 256; ++i) {
      float x = float(i) / 255.0f;
      l[size_t(i)] = x <= 0.04045f ? x * (1.0f / 12.92f) : std::pow((x + 0.055f) * (1.0f / 1.055f), 2.4f);
    }
    return l;
  }();
  return levels;
}

}  // namespace

bool readPngLinear(const std::string& path, std::span<const unsigned char> encoded, const ImageReadLimits& limits,
                   FloatImage& out) {
  PngSource source;
  source.bytes = encoded;
  if (encoded.empty() && !(source.file = std::fopen(path.c_str(), "rb"))) return false;
  Failure failure;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &failure, onError, onWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  int width = 0, height = 0, channels = 0;
  bool ok = info && readHeader(png, info, source, limits, width, height, channels);
  std::vector<png_byte> samples;
  if (ok) {
    samples.resize(size_t(width) * size_t(height) * size_t(channels));
    std::vector<png_bytep> rows(static_cast<size_t>(height));
    for (size_t y = 0; y < rows.size(); ++y) rows[y] = samples.data() + y * size_t(width) * size_t(channels);
    ok = readRows(png, rows.data());
  }
  if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  if (source.file) std::fclose(source.file);
  if (!ok) return false;
  const std::array<float, 256>& levels = srgbLevels();
  out = FloatImage(width, height, channels);
  for (size_t i = 0; i < samples.size(); ++i) out.values[i] = levels[samples[i]];
  return true;
}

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
