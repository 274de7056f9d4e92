#pragma once
// Writes a rendered image by extension: .exr .hdr .pfm linear float; .png .jpg .jpeg sRGB 8-bit.
// The file is written whole or not at all: to a temporary name in the same folder, then renamed.
#include <string>

#include "core/image.h"

namespace vkm {

enum class ImageEncoding { LinearFloat, Srgb8 };

// The encoding for the path's extension; throws Error(Input) for an unsupported extension or a
// folder that does not exist. Call before rendering so a bad path costs nothing.
ImageEncoding checkOutputPath(const std::string& path);

void writeImage(const std::string& path, const RenderedImage& image);

}  // namespace vkm
