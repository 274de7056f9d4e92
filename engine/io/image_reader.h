#pragma once
// Reads image files as linear float: sRGB-encoded files (PNG, JPEG) are decoded.
#include <OpenImageIO/imagebuf.h>

#include <string>

#include "core/image.h"

namespace vkm {

// All channels, linear; throws Error(Input) "cannot read image 'FILE': reason".
OIIO::ImageBuf readLinearImage(const std::string& file);

// Linear RGB (grey becomes RGB, alpha is dropped), in the renderer's image type.
RenderedImage readRgbImage(const std::string& file);

}  // namespace vkm
