#include "io/image_reader.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebufalgo.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "core/error.h"

namespace vkm {
namespace {

// Holds the process's stderr on /dev/null for its lifetime: image libraries (libpng) print their
// own messages there before OpenImageIO reports the same reason to us, which we report once.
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

// An OpenImageIO error as one clause (its messages may span lines).
std::string oneLine(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  for (size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at)) text.replace(at, 1, "; ");
  return text;
}

}  // namespace

OIIO::ImageBuf readLinearImage(const std::string& file, const std::vector<unsigned char>* encoded) {
  OIIO::ImageBuf src;
  std::string error;
  {
    // libpng prints while reading and again when a failed file is closed: the whole attempt.
    QuietStderr quiet;
    std::unique_ptr<OIIO::Filesystem::IOMemReader> memory;
    if (encoded) memory = std::make_unique<OIIO::Filesystem::IOMemReader>(encoded->data(), encoded->size());
    OIIO::ImageBuf attempt(file, 0, 0, nullptr, nullptr, memory.get());
    // The header first: a small file may claim a huge image, and reading it would allocate that.
    const OIIO::ImageSpec& spec = attempt.spec();
    uint64_t bytes = uint64_t(std::max(spec.width, 0)) * uint64_t(std::max(spec.height, 0)) *
                     uint64_t(std::max(spec.nchannels, 0)) * sizeof(float);
    if (attempt.has_error())
      error = oneLine(attempt.geterror());
    else if (spec.width > kMaxImageSide || spec.height > kMaxImageSide || bytes > kMaxImageBytes)
      error = "an image of " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
              std::to_string(spec.nchannels) + " is past the limit (" + std::to_string(kMaxImageSide) +
              " pixels a side, " + std::to_string(kMaxImageBytes >> 30) + " GiB as float)";
    else if (attempt.read(0, 0, true, OIIO::TypeDesc::FLOAT))
      src = std::move(attempt);
    else
      error = oneLine(attempt.geterror());
  }
  if (!error.empty() || !src.initialized()) fail(ErrorKind::Input, "cannot read image '" + file + "': " + error);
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
