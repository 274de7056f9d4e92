// Reading and writing image files through OpenImageIO.
#include <Imath/half.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>

#include "image_module/oiio_image_library.h"

namespace vkm::oiio {
namespace {

// Holds the process's stderr on /dev/null for its lifetime: image libraries (libpng) print their
// own messages there before OpenImageIO reports the same reason to us, which the caller reports once.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = dup(STDERR_FILENO);
    FILE* null = std::fopen("/dev/null", "w");
    if (saved_ >= 0 && null) dup2(fileno(null), STDERR_FILENO);
    if (null) std::fclose(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      dup2(saved_, STDERR_FILENO);
      close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

OIIO::TypeDesc typeOf(SampleType t) {
  switch (t) {
    case SampleType::Half: return OIIO::TypeDesc::HALF;
    case SampleType::UInt8: return OIIO::TypeDesc::UINT8;
    case SampleType::UInt16: return OIIO::TypeDesc::UINT16;
    case SampleType::UInt32: return OIIO::TypeDesc::UINT32;
    case SampleType::Float: break;
  }
  return OIIO::TypeDesc::FLOAT;
}

// Reads the whole image of `attempt` as float, refusing from its header an image past the limits.
std::string readChecked(OIIO::ImageBuf& attempt, const ImageReadLimits& limits) {
  const OIIO::ImageSpec& spec = attempt.spec();
  if (attempt.has_error()) return oneLine(attempt.geterror());
  uint64_t bytes = uint64_t(std::max(spec.width, 0)) * uint64_t(std::max(spec.height, 0)) *
                   uint64_t(std::max(spec.nchannels, 0)) * sizeof(float);
  if (spec.width > limits.maxSide || spec.height > limits.maxSide || bytes > limits.maxFloatBytes)
    return "an image of " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
           std::to_string(spec.nchannels) + " is past the limit (" + std::to_string(limits.maxSide) +
           " pixels a side, " + std::to_string(limits.maxFloatBytes >> 30) + " GiB as float)";
  if (!attempt.read(0, 0, true, OIIO::TypeDesc::FLOAT)) return oneLine(attempt.geterror());
  return "";
}

OIIO::ImageSpec fileSpecOf(const FloatImage& image, const ImageFileSpec& spec) {
  OIIO::ImageSpec s(image.width, image.height, image.channels, typeOf(spec.format));
  if (spec.channelNames.size() == size_t(image.channels)) s.channelnames = spec.channelNames;
  s.alpha_channel = spec.alphaChannel;
  for (const auto& [name, value] : spec.text) s.attribute(name, value);
  for (const auto& [name, m] : spec.matrices) s.attribute(name, OIIO::TypeMatrix44, m.data());
  if (spec.fullWidth > 0) {
    s.x = spec.x;
    s.y = spec.y;
    s.full_x = s.full_y = 0;
    s.full_width = spec.fullWidth;
    s.full_height = spec.fullHeight;
  }
  if (!spec.channelFormats.empty())
    for (SampleType t : spec.channelFormats) s.channelformats.push_back(typeOf(t));
  return s;
}

// Per-channel formats: OpenImageIO's conversion to integers is normalised (2.0 would become
// UINT32_MAX), so the native bytes are packed here: half, float or the integer itself.
std::vector<unsigned char> nativeChannels(const FloatImage& image, const OIIO::ImageSpec& fileSpec) {
  const size_t channels = size_t(fileSpec.nchannels), pixels = image.pixels();
  std::vector<unsigned char> native(pixels * fileSpec.pixel_bytes(true));
  unsigned char* dst = native.data();
  for (size_t p = 0; p < pixels; ++p)
    for (size_t c = 0; c < channels; ++c) {
      float v = image.values[p * channels + c];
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

std::string oneLine(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  for (size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at)) text.replace(at, 1, "; ");
  return text;
}

std::string OiioImageLibrary::readLinear(const std::string& file, std::span<const unsigned char> encoded,
                                         const ImageReadLimits& limits, FloatImage& out) const try {
  OIIO::ImageBuf src;
  std::string error;
  {
    // libpng prints while reading and again when a failed file is closed: the whole attempt.
    QuietStderr quiet;
    std::unique_ptr<OIIO::Filesystem::IOMemReader> memory;
    if (!encoded.empty())
      memory = std::make_unique<OIIO::Filesystem::IOMemReader>(const_cast<unsigned char*>(encoded.data()), encoded.size());
    OIIO::ImageBuf attempt(file, 0, 0, nullptr, nullptr, memory.get());
    error = readChecked(attempt, limits);
    if (error.empty()) src = std::move(attempt);
  }
  if (!error.empty()) return error;
  if (!src.initialized()) return "no image";
  std::string space = src.spec().get_string_attribute("oiio:ColorSpace", "");
  bool srgb = space == "sRGB" || (space.empty() && src.spec().format == OIIO::TypeDesc::UINT8);
  if (srgb) {
    OIIO::ImageBuf linear;
    if (!OIIO::ImageBufAlgo::colorconvert(linear, src, "sRGB", "linear"))
      return "sRGB decoding failed: " + oneLine(linear.geterror());
    src = std::move(linear);
  }
  return unwrap(src, out);
} catch (const std::exception& e) {
  return e.what();
}

std::string OiioImageLibrary::readSize(const std::string& file, int& width, int& height) const try {
  OIIO::ImageBuf header(file);
  if (!header.init_spec(file, 0, 0)) return oneLine(header.geterror());
  width = header.spec().width;
  height = header.spec().height;
  return "";
} catch (const std::exception& e) {
  return e.what();
}

std::string OiioImageLibrary::write(const std::string& path, const FloatImage& image, const ImageFileSpec& spec,
                                    const std::function<void()>& created) const try {
  if (image.values.size() != image.pixels() * size_t(image.channels)) return "the image's values do not fill it";
  if (!spec.channelFormats.empty() && spec.channelFormats.size() != size_t(image.channels))
    return "a channel format for each channel, or none";
  OIIO::ImageSpec fileSpec = fileSpecOf(image, spec);
  std::unique_ptr<OIIO::ImageOutput> file = OIIO::ImageOutput::create(path);
  bool ok = file && file->open(path, fileSpec);
  created();  // open made the file, or failed: either way it is there to commit or discard
  if (ok) {
    if (fileSpec.channelformats.empty())
      ok = file->write_image(OIIO::TypeDesc::FLOAT, image.values.data());
    else
      ok = file->write_image(OIIO::TypeDesc::UNKNOWN, nativeChannels(image, fileSpec).data());
    ok = ok && file->close();
  }
  if (ok) return "";
  std::string reason = file ? file->geterror() : OIIO::geterror();
  if (!file) reason = "this OpenImageIO build cannot write '" + path.substr(path.find_last_of('.') + 1) + "' files" +
                      (reason.empty() ? "" : " (" + oneLine(reason) + ")");
  if (file) file->close();
  return reason.empty() ? std::string("unknown reason") : oneLine(reason);
} catch (const std::exception& e) {
  return e.what();
}

}  // namespace vkm::oiio
