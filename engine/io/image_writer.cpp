#include "io/image_writer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "core/threads.h"
#include "io/atomic_file.h"
#include "io/image_library.h"
#include "io/png_file.h"

namespace vkm {
namespace {

// The text the metadata gives, DateTime included where asked (OpenImageIO's EXR writer stamps the
// current time where none is given, so a reproducible image gets a fixed one).
void applyMetadata(ImageFileSpec& s, const ImageMetadata& metadata) {
  s.text.insert(s.text.end(), metadata.text.begin(), metadata.text.end());
  auto matrix = [](const glm::mat4& m) {
    std::array<float, 16> values;
    std::memcpy(values.data(), &m[0][0], sizeof values);
    return values;
  };
  if (metadata.worldToCamera) s.matrices.emplace_back("worldtocamera", matrix(*metadata.worldToCamera));
  if (metadata.worldToNdc) s.matrices.emplace_back("worldtoscreen", matrix(*metadata.worldToNdc));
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
  s.text.emplace_back("DateTime", stamp);
}

// Writes `image` as `fileSpec` says, through a temporary file: PNG with libpng, the rest through
// the image library.
void writeThroughLibrary(const std::string& path, const FloatImage& image, const ImageFileSpec& fileSpec) {
  const bool png = lowerExtension(path) == ".png";
  const ImageLibrary* library = png ? nullptr : &imageLibrary();
  std::string temp, error;
  {
    std::optional<TemporaryCreation> creating(std::in_place);  // until the file exists
    temp = temporaryPathFor(path);
    auto created = [&] { creating.reset(); };
    error = png ? writePng(temp, image, fileSpec, created) : library->write(temp, image, fileSpec, created);
  }
  if (!error.empty()) {
    discardTemporary(temp);
    fail(ErrorKind::Input, path + ": cannot write image: " + error);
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
  return encoding;
}

bool writerNeedsImageLibrary(const std::string& path) {
  std::string ext = lowerExtension(path);
  return ext != ".png" && ext != ".pfm";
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
  parallelFor(pixels, [&](size_t p) {
    for (int c = 0; c < 3; ++c) {
      float v = image.rgb[p * 3 + size_t(c)] * gain;
      rgba[p * size_t(colour) + size_t(c)] = std::isfinite(v) ? v : (v > 0 ? 3.4028235e38f : 0.0f);
    }
    if (format.alpha) rgba[p * 4 + 3] = image.aovs.alpha[p];
  });
  return rgba;
}

// PNG's colour: sRGB-encoded and, with alpha, unassociated (the premultiplied linear colour
// divided by the coverage first; nothing where nothing was covered).
void unassociatedSrgb(FloatImage& image, bool alpha) {
  const size_t channels = size_t(image.channels);
  parallelFor(image.pixels(), [&](size_t p) {
    float* v = image.values.data() + p * channels;
    const float coverage = alpha ? v[3] : 1.0f;
    for (size_t c = 0; c < 3; ++c) v[c] = coverage > 0 ? srgbEncode(std::clamp(v[c] / coverage, 0.0f, 1.0f)) : 0.0f;
  });
}

// The file's channels (colour, alpha, then each layer's), data window and per-channel formats.
ImageFileSpec imageFileSpec(const ImageMetadata& metadata, const ImageFormat& format,
                            const std::vector<ImageLayer>& layers, ImageEncoding encoding, const std::string& ext) {
  const int colour = format.alpha ? 4 : 3;
  ImageFileSpec fileSpec;
  fileSpec.channelNames = {"R", "G", "B"};
  if (format.alpha) fileSpec.channelNames.push_back("A");
  for (const ImageLayer& l : layers)
    for (const std::string& c : l.channels) fileSpec.channelNames.push_back(l.name + "." + c);
  fileSpec.alphaChannel = format.alpha ? 3 : -1;
  fileSpec.text.emplace_back("oiio:ColorSpace", encoding == ImageEncoding::Srgb8 ? "sRGB" : "linear");
  applyMetadata(fileSpec, metadata);
  if (ext == ".exr" && metadata.fullWidth > 0) {
    fileSpec.x = metadata.originX;
    fileSpec.y = metadata.originY;
    fileSpec.fullWidth = metadata.fullWidth;
    fileSpec.fullHeight = metadata.fullHeight;
  }
  if (encoding == ImageEncoding::Srgb8) {
    fileSpec.format = format.bits == 16 ? SampleType::UInt16 : SampleType::UInt8;
  } else if (format.half || !layers.empty()) {
    // Colour (and alpha) half where asked; layers 32-bit float, ids 32-bit unsigned.
    fileSpec.format = format.half ? SampleType::Half : SampleType::Float;
    fileSpec.channelFormats.assign(size_t(colour), fileSpec.format);
    for (const ImageLayer& l : layers)
      fileSpec.channelFormats.insert(fileSpec.channelFormats.end(), l.channels.size(),
                                     l.integer ? SampleType::UInt32 : SampleType::Float);
  }
  return fileSpec;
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
  FloatImage encoded;  // no values of its own: they are the exposed colour, not a cleared copy
  encoded.width = int(image.width);
  encoded.height = int(image.height);
  encoded.channels = colour;
  encoded.values = exposedColour(image, format);
  if (ext == ".pfm") return writePfm(path, image.width, image.height, 3, encoded.values.data());

  if (encoding == ImageEncoding::Srgb8 && ext == ".png") {
    unassociatedSrgb(encoded, format.alpha);
  } else if (encoding == ImageEncoding::Srgb8) {
    std::string error = imageLibrary().linearToSrgb(encoded, -1);
    if (!error.empty()) fail(ErrorKind::Internal, path + ": " + error);
  }
  const ImageFileSpec fileSpec = imageFileSpec(metadata, format, layers, encoding, ext);
  const size_t channels = fileSpec.channelNames.size();
  if (channels == size_t(colour)) return writeThroughLibrary(path, encoded, fileSpec);  // no layers
  FloatImage all(int(image.width), int(image.height), int(channels));
  for (size_t p = 0; p < pixels; ++p)
    std::copy_n(encoded.values.data() + p * size_t(colour), colour, all.values.data() + p * channels);
  size_t offset = size_t(colour);
  for (const ImageLayer& l : layers) {
    size_t n = l.channels.size();
    if (l.values.size() != pixels * n) fail(ErrorKind::Internal, path + ": layer " + l.name + " has the wrong size");
    for (size_t p = 0; p < pixels; ++p)
      for (size_t c = 0; c < n; ++c) all.values[p * channels + offset + c] = l.values[p * n + c];
    offset += n;
  }
  writeThroughLibrary(path, all, fileSpec);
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
  FloatImage file(int(width), int(height), stored);
  file.values = std::move(data);
  ImageFileSpec fileSpec;
  if (encoding == ImageEncoding::Srgb8) fileSpec.format = bits == 16 && ext == ".png" ? SampleType::UInt16 : SampleType::UInt8;
  applyMetadata(fileSpec, metadata);
  writeThroughLibrary(path, file, fileSpec);
}

}  // namespace vkm
