#pragma once
// Writes a rendered image by extension: .exr .hdr .pfm linear float (.pfm where OpenImageIO has a
// writer for it); .png .jpg .jpeg sRGB 8-bit.
// The file is written whole or not at all: to a temporary name in the same folder, then renamed.
#include <string>

#include "core/image.h"

namespace vkm {

enum class ImageEncoding { LinearFloat, Srgb8 };

// The encoding for the path's extension; throws Error(Input) for an unsupported extension, one
// this OpenImageIO build has no writer for, or a folder that does not exist or is not writable.
// Call before rendering so a bad path costs nothing.
ImageEncoding checkOutputPath(const std::string& path);
// The same without the folder checks (for outputs whose folders are yet to be made).
ImageEncoding checkOutputFormat(const std::string& path);

void writeImage(const std::string& path, const RenderedImage& image);

}  // namespace vkm
