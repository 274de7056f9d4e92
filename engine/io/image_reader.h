#pragma once
// Reads image files as linear float: sRGB-encoded files (PNG, JPEG) are decoded. 8-bit PNGs
// without alpha are read with libpng (io/png_file.h), the rest by the image library.
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "io/float_image.h"

namespace vkm {

// Images larger than this are refused from their header, before any pixel is read (a texture
// past the device's maxImageDimension2D is refused later anyway; this bounds the allocation).
inline constexpr int kMaxImageSide = 65536;
inline constexpr uint64_t kMaxImageBytes = uint64_t(4) << 30;

// All channels, linear; throws Error(Input) "cannot read image 'FILE': reason". With `bytes`, the
// image is decoded from them (an image inside a model file), `file` naming it (its extension picks
// the format).
FloatImage readLinearImage(const std::string& file, const std::vector<unsigned char>* bytes = nullptr);

// Linear RGB (grey becomes RGB, alpha is dropped), in the renderer's image type.
RenderedImage readRgbImage(const std::string& file);

}  // namespace vkm
