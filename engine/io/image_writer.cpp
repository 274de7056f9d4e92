#include "io/image_writer.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <Imath/half.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "io/atomic_file.h"

namespace vkm {
namespace {

// The text the metadata gives, DateTime included where asked (OpenImageIO's EXR writer stamps the
// current time where none is given, so a reproducible image gets a fixed one).
void applyMetadata(OIIO::ImageSpec& s, const ImageMetadata& metadata) {
  for (const auto& [name, value] : metadata.text) s.attribute(name, value);
  if (metadata.worldToCamera) s.attribute("worldtocamera", OIIO::TypeMatrix44, &(*metadata.worldToCamera)[0][0]);
  if (metadata.worldToNdc) s.attribute("worldtoscreen", OIIO::TypeMatrix44, &(*metadata.worldToNdc)[0][0]);
  if (metadata.date == DateStamp::Library) return;
  std::time_t when = std::time(nullptr);
  std::tm parts{};
  if (metadata.date == DateStamp::Fixed) {
    const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
    when = epoch && *epoch ? std::time_t(std::strtoll(epoch, nullptr, 10)) : std::time_t(0);
    gmtime_r(&when, &parts);
  } else {
    localtime_r(&when, &parts);
  }
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y:%m:%d %H:%M:%S", &parts);
  s.attribute("DateTime", stamp);
}

// Writes `pixels` as `fileSpec` says, through a temporary file: floats, or, where the spec has
// per-channel formats, each channel in its own (`format` TypeUnknown: native data).
void writeThroughOiio(const std::string& path, const OIIO::ImageSpec& fileSpec, const void* pixels,
                      OIIO::TypeDesc format = OIIO::TypeDesc::FLOAT) {
  std::string temp;
  std::unique_ptr<OIIO::ImageOutput> file;
  bool ok = false;
  {
    TemporaryCreation creating;  // until the file exists (open creates it)
    temp = temporaryPathFor(path);
    file = OIIO::ImageOutput::create(temp);
    ok = file && file->open(temp, fileSpec);
  }
  ok = ok && file->write_image(format, pixels) && file->close();
  if (!ok) {
    std::string reason = file ? file->geterror() : OIIO::geterror();
    if (file) file->close();
    discardTemporary(temp);
    fail(ErrorKind::Input, path + ": cannot write image: " + (reason.empty() ? std::string("unknown reason") : reason));
  }
  commitTemporary(temp, path);
}

// Portable float map: "PF" (RGB) or "Pf" (grey), little-endian (negative scale), rows bottom up.
void writePfm(const std::string& path, uint32_t width, uint32_t height, int channels, const float* values) {
  if (channels != 1 && channels != 3) fail(ErrorKind::Internal, path + ": PFM holds 1 or 3 channels");
  std::string data = std::string(channels == 3 ? "PF" : "Pf") + "\n" + std::to_string(width) + " " +
                     std::to_string(height) + "\n-1.0\n";
  size_t header = data.size(), row = size_t(width) * size_t(channels);
  data.resize(header + row * height * sizeof(float));
  for (uint32_t y = 0; y < height; ++y) {
    const float* src = values + size_t(height - 1 - y) * row;
    char* dst = data.data() + header + size_t(y) * row * sizeof(float);
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(dst, src, row * sizeof(float));
    } else {
      for (size_t i = 0; i < row; ++i) {
        uint32_t bits = std::bit_cast<uint32_t>(src[i]);
        for (int b = 0; b < 4; ++b) dst[i * 4 + size_t(b)] = char(bits >> (8 * b));
      }
    }
  }
  writeFileAtomically(path, data);
}

}  // namespace

ImageEncoding checkOutputFormat(const std::string& path) {
  std::string ext = lowerExtension(path);
  ImageEncoding encoding;
  if (ext == ".exr" || ext == ".hdr" || ext == ".pfm") encoding = ImageEncoding::LinearFloat;
  else if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") encoding = ImageEncoding::Srgb8;
  else
    fail(ErrorKind::Input, path + ": unsupported output format '" + (ext.empty() ? std::string("(none)") : ext) +
                               "' (use .exr, .hdr or .pfm for linear float, .png or .jpg for sRGB)");
  // The format's writer must exist in this OpenImageIO build, known now rather than after the
  // render (PFM is written here).
  if (ext != ".pfm" && !OIIO::ImageOutput::create(path))
    fail(ErrorKind::Input, path + ": this OpenImageIO build cannot write '" + ext + "' files (use .exr or .pfm for linear float)");
  return encoding;
}

ImageEncoding checkOutputPath(const std::string& path) {
  ImageEncoding encoding = checkOutputFormat(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(ErrorKind::Input, path + ": is a directory");
  checkWritablePath(path);
  return encoding;
}

std::optional<ImageFormatProblem> imageFormatProblem(const std::string& path, const ImageFormat& format) {
  std::string ext = lowerExtension(path);
  if (format.alpha && ext != ".exr" && ext != ".png")
    return ImageFormatProblem{"alpha", "true", "'" + ext + "' files have no alpha channel (use .exr or .png)"};
  if (format.half && ext != ".exr")
    return ImageFormatProblem{"half", "true", "only .exr stores half floats (" + ext + " is written as " +
                                                  (ext == ".hdr" ? "RGBE" : ext == ".pfm" ? "32-bit float" : "integers") +
                                                  ")"};
  if (format.bits != 8 && format.bits != 16)
    return ImageFormatProblem{"bits", std::to_string(format.bits), "must be 8 or 16"};
  if (format.bits == 16 && ext != ".png")
    return ImageFormatProblem{"bits", "16", "only .png stores 16-bit integers (use .exr for more than 8 bits of " + ext + ")"};
  if (!std::isfinite(format.exposure) || std::abs(format.exposure) > 100)
    return ImageFormatProblem{"exposure", formatNumber(format.exposure), "must be a number of stops from -100 to 100"};
  return std::nullopt;
}

void checkImageFormat(const std::string& path, const ImageFormat& format) {
  if (auto problem = imageFormatProblem(path, format))
    fail(ErrorKind::Input, path + ": " + problem->field + ": " + problem->reason);
}

namespace {

// The colour (and alpha) as floats, times the exposure's gain; non-finite values made storable.
std::vector<float> exposedColour(const RenderedImage& image, const ImageFormat& format) {
  const size_t pixels = size_t(image.width) * image.height;
  const float gain = float(std::exp2(format.exposure));
  const int colour = format.alpha ? 4 : 3;
  std::vector<float> rgba(pixels * size_t(colour));
  for (size_t p = 0; p < pixels; ++p) {
    for (int c = 0; c < 3; ++c) {
      float v = image.rgb[p * 3 + size_t(c)] * gain;
      rgba[p * size_t(colour) + size_t(c)] = std::isfinite(v) ? v : (v > 0 ? 3.4028235e38f : 0.0f);
    }
    if (format.alpha) rgba[p * 4 + 3] = image.aovs.alpha[p];
  }
  return rgba;
}

// The file's channels (colour, alpha, then each layer's), data window and per-channel formats.
OIIO::ImageSpec imageFileSpec(const RenderedImage& image, const ImageMetadata& metadata, const ImageFormat& format,
                              const std::vector<ImageLayer>& layers, ImageEncoding encoding, const std::string& ext) {
  const int colour = format.alpha ? 4 : 3;
  std::vector<std::string> names{"R", "G", "B"};
  if (format.alpha) names.push_back("A");
  for (const ImageLayer& l : layers)
    for (const std::string& c : l.channels) names.push_back(l.name + "." + c);
  OIIO::ImageSpec fileSpec(int(image.width), int(image.height), int(names.size()), OIIO::TypeDesc::FLOAT);
  fileSpec.channelnames = names;
  fileSpec.alpha_channel = format.alpha ? 3 : -1;
  fileSpec.attribute("oiio:ColorSpace", encoding == ImageEncoding::Srgb8 ? "sRGB" : "linear");
  applyMetadata(fileSpec, metadata);
  if (ext == ".exr" && metadata.fullWidth > 0) {
    fileSpec.x = metadata.originX;
    fileSpec.y = metadata.originY;
    fileSpec.full_x = fileSpec.full_y = 0;
    fileSpec.full_width = metadata.fullWidth;
    fileSpec.full_height = metadata.fullHeight;
  }
  if (encoding == ImageEncoding::Srgb8) {
    fileSpec.set_format(format.bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
  } else if (format.half || !layers.empty()) {
    // Colour (and alpha) half where asked; layers 32-bit float, ids 32-bit unsigned (set_format
    // clears per-channel formats, so it comes first).
    fileSpec.set_format(format.half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    fileSpec.channelformats.assign(size_t(colour), format.half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    for (const ImageLayer& l : layers)
      for (size_t c = 0; c < l.channels.size(); ++c)
        fileSpec.channelformats.push_back(l.integer ? OIIO::TypeDesc::UINT32 : OIIO::TypeDesc::FLOAT);
  }
  return fileSpec;
}

// Per-channel formats: OpenImageIO's conversion to integers is normalised (2.0 would become
// UINT32_MAX), so the native bytes are packed here: half, float or the integer itself.
std::vector<unsigned char> nativeChannels(const std::vector<float>& all, const OIIO::ImageSpec& fileSpec) {
  const size_t channels = size_t(fileSpec.nchannels), pixels = all.size() / channels;
  std::vector<unsigned char> native(pixels * fileSpec.pixel_bytes(true));
  unsigned char* dst = native.data();
  for (size_t p = 0; p < pixels; ++p)
    for (size_t c = 0; c < channels; ++c) {
      float v = all[p * channels + c];
      OIIO::TypeDesc t = fileSpec.channelformats[c];
      if (t == OIIO::TypeDesc::HALF) {
        Imath::half h(v);
        std::memcpy(dst, &h, sizeof h);
        dst += sizeof h;
      } else if (t == OIIO::TypeDesc::UINT32) {
        uint32_t u = v > 0 ? uint32_t(std::min(v, 4294967040.0f)) : 0u;
        std::memcpy(dst, &u, sizeof u);
        dst += sizeof u;
      } else {
        std::memcpy(dst, &v, sizeof v);
        dst += sizeof v;
      }
    }
  return native;
}

}  // namespace

void writeImage(const std::string& path, const RenderedImage& image, const ImageMetadata& metadata,
                const ImageFormat& format, const std::vector<ImageLayer>& layers) {
  ImageEncoding encoding = checkOutputPath(path);
  checkImageFormat(path, format);
  std::string ext = lowerExtension(path);
  if (!layers.empty() && ext != ".exr") fail(ErrorKind::Internal, path + ": only EXR files hold layers");
  const size_t pixels = size_t(image.width) * image.height;
  if (format.alpha && image.aovs.alpha.size() != pixels) fail(ErrorKind::Internal, path + ": alpha: no coverage to write");
  const int colour = format.alpha ? 4 : 3;
  std::vector<float> rgba = exposedColour(image, format);
  if (ext == ".pfm") return writePfm(path, image.width, image.height, 3, rgba.data());

  OIIO::ImageSpec spec(int(image.width), int(image.height), colour, OIIO::TypeDesc::FLOAT);
  if (format.alpha) spec.alpha_channel = 3;
  OIIO::ImageBuf linear(spec, rgba.data());
  OIIO::ImageBuf encoded;
  if (encoding == ImageEncoding::Srgb8) {
    // Premultiplied colour is un-premultiplied, converted and premultiplied again; the PNG writer
    // stores it unassociated.
    if (!OIIO::ImageBufAlgo::colorconvert(encoded, linear, "linear", "sRGB", true))
      fail(ErrorKind::Internal, path + ": sRGB conversion failed: " + encoded.geterror());
  } else {
    encoded.copy(linear);
  }

  OIIO::ImageSpec fileSpec = imageFileSpec(image, metadata, format, layers, encoding, ext);
  const size_t channels = size_t(fileSpec.nchannels);
  std::vector<float> all(pixels * channels);
  if (!encoded.get_pixels(encoded.roi(), OIIO::TypeDesc::FLOAT, all.data(), channels * sizeof(float)))
    fail(ErrorKind::Internal, path + ": " + encoded.geterror());
  size_t offset = size_t(colour);
  for (const ImageLayer& l : layers) {
    size_t n = l.channels.size();
    if (l.values.size() != pixels * n) fail(ErrorKind::Internal, path + ": layer " + l.name + " has the wrong size");
    for (size_t p = 0; p < pixels; ++p)
      for (size_t c = 0; c < n; ++c) all[p * channels + offset + c] = l.values[p * n + c];
    offset += n;
  }
  if (fileSpec.channelformats.empty()) return writeThroughOiio(path, fileSpec, all.data());
  writeThroughOiio(path, fileSpec, nativeChannels(all, fileSpec).data(), OIIO::TypeDesc::UNKNOWN);
}

void writeDataImage(const std::string& path, uint32_t width, uint32_t height, int channels,
                    const std::vector<float>& values, const ImageMetadata& metadata, int bits) {
  ImageEncoding encoding = checkOutputPath(path);
  std::string ext = lowerExtension(path);
  if (ext == ".pfm") {
    if (channels == 1 || channels == 3) return writePfm(path, width, height, channels, values.data());
  }
  // RGBE and PFM take 1 or 3 channels, JPEG and PNG 1 to 4: others are widened to 3 (grey).
  std::vector<float> data = values;
  int stored = channels;
  bool grey = channels == 1 && (ext == ".hdr");
  if (grey) {
    stored = 3;
    data.resize(values.size() * 3);
    for (size_t i = 0; i < values.size(); ++i) data[3 * i] = data[3 * i + 1] = data[3 * i + 2] = values[i];
  }
  for (float& v : data)
    if (!std::isfinite(v)) v = 0;
  OIIO::ImageSpec fileSpec(int(width), int(height), stored, OIIO::TypeDesc::FLOAT);
  if (encoding == ImageEncoding::Srgb8)
    fileSpec.set_format(bits == 16 && ext == ".png" ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
  applyMetadata(fileSpec, metadata);
  writeThroughOiio(path, fileSpec, data.data());
}

}  // namespace vkm
