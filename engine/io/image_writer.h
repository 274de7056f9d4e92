#pragma once
// Writes a rendered image by extension: .exr .hdr .pfm linear float (.pfm where OpenImageIO has a
// writer for it); .png .jpg .jpeg sRGB 8-bit.
// The file is written whole or not at all: to a temporary name in the same folder, then renamed.
#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/image.h"

namespace vkm {

enum class ImageEncoding { LinearFloat, Srgb8 };

// The encoding for the path's extension; throws Error(Input) for an unsupported extension, one
// this OpenImageIO build has no writer for, or a folder that does not exist or is not writable.
// Call before rendering so a bad path costs nothing.
ImageEncoding checkOutputPath(const std::string& path);
// The same without the folder checks (for outputs whose folders are yet to be made).
ImageEncoding checkOutputFormat(const std::string& path);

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
};

void writeImage(const std::string& path, const RenderedImage& image, const ImageMetadata& metadata = {});

}  // namespace vkm
