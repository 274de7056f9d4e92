#pragma once
// What vkmarch asks of OpenImageIO, behind one interface. The library lives in a module of its own,
// libvkmarch_image_io.so (engine/image_module/), loaded on first use, or in the background once a
// render's set-up is done (startLoadingImageLibrary). Debian 12's OpenImageIO brings about 260
// shared libraries (OpenCV, FFmpeg, GDAL, OpenVDB, Poppler, ...): linked into the executable, the
// dynamic loader's symbol lookups over them cost every process 0.25-0.45 s before main, whether it
// touches an image or not. PNG files are written without it (io/png_file.h).
//
// Every call returns "" or the library's reason on one line; none throws. The module holds no
// vkmarch code but this header's types, so it is built and versioned with the executable
// (kImageLibraryInterface).
#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "io/float_image.h"

namespace vkm {

// Bumped whenever ImageLibrary or the types it takes change: a module built for another version
// is refused, never called.
inline constexpr int kImageLibraryInterface = 3;

enum class SampleType : uint8_t { Float, Half, UInt8, UInt16, UInt32 };

// How a file stores the FloatImage written into it.
struct ImageFileSpec {
  std::vector<std::string> channelNames;  // one a channel
  int alphaChannel = -1;
  // Every channel's storage; integer types hold [0, 1] scaled to their range.
  SampleType format = SampleType::Float;
  // Where not empty (EXR), each channel's own storage, the value stored as it is: half, float, or
  // an unsigned integer (ids) rounded down and clamped to [0, 2^32).
  std::vector<SampleType> channelFormats;
  std::vector<std::pair<std::string, std::string>> text;  // string attributes
  // 4x4 float matrices (column-major, as glm stores them): EXR's worldtocamera, worldtoscreen.
  std::vector<std::pair<std::string, std::array<float, 16>>> matrices;
  // A crop of a larger frame (EXR): the data window's origin inside a fullWidth x fullHeight
  // display window; fullWidth 0: the image is the whole frame.
  int x = 0, y = 0, fullWidth = 0, fullHeight = 0;
};

// Images past either bound are refused from their header, before any pixel is read.
struct ImageReadLimits {
  int maxSide = 0;
  uint64_t maxFloatBytes = 0;  // width x height x channels x 4
};

class ImageLibrary {
 public:
  virtual ~ImageLibrary() = default;

  // The image in `file`, or decoded from `encoded` where that is not empty (`file` names it: its
  // extension picks the format), every channel as linear float: sRGB-encoded files are decoded.
  virtual std::string readLinear(const std::string& file, std::span<const unsigned char> encoded,
                                 const ImageReadLimits& limits, FloatImage& out) const = 0;
  // The size from the header alone.
  virtual std::string readSize(const std::string& file, int& width, int& height) const = 0;
  // Writes `image` to `path` as `spec` says; `created` runs once the file exists.
  virtual std::string write(const std::string& path, const FloatImage& image, const ImageFileSpec& spec,
                            const std::function<void()>& created) const = 0;

  // sRGB encoding of linear values and back, on the colour channels (all but `alphaChannel`; with
  // one, colour is taken as premultiplied by it and left so).
  virtual std::string linearToSrgb(FloatImage& image, int alphaChannel) const = 0;
  virtual std::string srgbToLinear(FloatImage& image) const = 0;
  // `image` scaled to width x height (the library's default filter for the direction).
  virtual std::string resize(const FloatImage& image, int width, int height, FloatImage& out) const = 0;
  // `text` with its baseline's left end at (x, y); false where no font was found or the text does
  // not fit the image.
  virtual bool drawText(FloatImage& image, int x, int y, const std::string& text, int size,
                        const std::array<float, 3>& colour) const = 0;
  // A one-channel field in [0, 1] through a named colour map ("turbo"), as sRGB-encoded RGB.
  virtual std::string colourMap(const FloatImage& field, const std::string& map, FloatImage& out) const = 0;
  // Pixels Yee et al.'s perceptual metric tells apart (100 cd/m^2, a 45 degree field of view), or
  // -1 where the comparison failed. Both images are linear RGB of one size.
  virtual int64_t perceptibleDifferences(const FloatImage& test, const FloatImage& reference) const = 0;
};

// The library: loads it on the first call, or waits for the load startLoadingImageLibrary began.
// Throws Error(Internal) naming the module and the reason where it cannot be loaded. The module is
// looked for, in order: $VKMARCH_IMAGE_LIBRARY (a file, and only it), beside the running
// executable, in the installed layout's LIBDIR/vkmarch (from BINDIR: ../lib/vkmarch), then the
// build tree's copy.
const ImageLibrary& imageLibrary();

// Begins loading the library on a thread of its own and returns. Call it once the set-up has
// started its threads (the device's, the renderer's): glibc's dlopen holds the loader's TLS lock
// for the whole load (0.3 s), and every thread start (and any other load) waits for it.
void startLoadingImageLibrary();

}  // namespace vkm
