#pragma once
// Writes a rendered image by extension: .exr .hdr .pfm linear float; .png .jpg .jpeg sRGB (PNG 8 or
// 16 bits a channel, JPEG 8). EXR can carry an alpha channel, half-float colour and extra layers
// (the AOVs); PNG an alpha channel. PNG is written with libpng and PFM here (Debian's OpenImageIO
// has no PFM writer), neither loading the image library; the rest go through it.
// The file is written whole or not at all: to a temporary name in the same folder, then renamed.
#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/image.h"

namespace vkm {

enum class ImageEncoding { LinearFloat, Srgb8 };

// How the colour is stored (render's --exposure, --alpha, --half, --bits).
struct ImageFormat {
  double exposure = 0;  // stops: linear colour times 2^exposure before encoding
  bool alpha = false;   // an A channel: RenderedImage::aovs.alpha, the colour premultiplied by it
  bool half = false;    // EXR: colour and alpha as half floats
  int bits = 8;         // PNG: 8 or 16 bits a channel
};

// Extra channels of an EXR (layer.channel names, e.g. normal.X): `channels` values a pixel.
struct ImageLayer {
  std::string name;
  std::vector<std::string> channels;
  std::vector<float> values;  // interleaved, width * height * channels.size()
  bool integer = false;       // stored as 32-bit unsigned integers (ids)
};

// The encoding for the path's extension; throws Error(Input) for an unsupported extension, or a
// folder that does not exist or is not writable. Call before rendering so a bad path costs nothing.
// (Whether the image library has the extension's writer is known only once it is loaded, which
// this does not wait for: Debian's OpenImageIO writes every extension taken here.)
ImageEncoding checkOutputPath(const std::string& path);
// The same without the folder checks (for outputs whose folders are yet to be made).
ImageEncoding checkOutputFormat(const std::string& path);
// What keeps the path's format from storing `format` (alpha: EXR and PNG; half: EXR; 16 bits:
// PNG; exposure within +-100 stops): the ImageFormat field, its value and why. Callers name the
// field in their own terms (a command-line option, a job file's JSON path).
struct ImageFormatProblem {
  std::string field;  // alpha, half, bits or exposure
  std::string value;  // the field's value as written, for a message
  std::string reason;
};
std::optional<ImageFormatProblem> imageFormatProblem(const std::string& path, const ImageFormat& format);
// Throws Error(Input) "PATH: FIELD: REASON" for a problem.
void checkImageFormat(const std::string& path, const ImageFormat& format);

// What an image says about how it was made: name/value text (EXR string attributes, PNG text
// chunks; `Software`, `vkmarch:scene`, `vkmarch:settings`, ...) and, in EXR, the camera's
// world-to-camera and world-to-NDC matrices (OpenEXR's standard worldToCamera and worldToNDC).
enum class DateStamp {
  Library,  // as OpenImageIO does: EXR gets the current time, PNG none (byte-identical frames)
  Now,      // the current time
  Fixed,    // SOURCE_DATE_EPOCH's (the reproducible-builds convention), else 1970:01:01 00:00:00
};
struct ImageMetadata {
  std::vector<std::pair<std::string, std::string>> text;
  std::optional<glm::mat4> worldToCamera, worldToNdc;
  DateStamp date = DateStamp::Library;
  // A crop of a larger frame: where the image lies in it (EXR: its data window inside the frame's
  // display window). fullWidth 0: the image is the whole frame.
  int originX = 0, originY = 0, fullWidth = 0, fullHeight = 0;
};

// Whether writing the path's format loads the image library (OpenImageIO): all but PNG (libpng)
// and PFM (written here).
bool writerNeedsImageLibrary(const std::string& path);

void writeImage(const std::string& path, const RenderedImage& image, const ImageMetadata& metadata = {},
                const ImageFormat& format = {}, const std::vector<ImageLayer>& layers = {});

// One plane of `channels` linear values a pixel as its own image, as is (no sRGB conversion, no
// exposure): for data such as normals or depth. PNG stores [0, 1] in 8 or 16 bits.
void writeDataImage(const std::string& path, uint32_t width, uint32_t height, int channels,
                    const std::vector<float>& values, const ImageMetadata& metadata = {}, int bits = 8);

}  // namespace vkm
