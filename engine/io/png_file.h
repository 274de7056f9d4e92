#pragma once
// PNG files written and read with libpng directly, not through the image library: the common
// output of a one-frame render, and a scene's 8-bit PNG textures, then never load OpenImageIO
// (0.3-0.45 s of one core on Debian 12, see io/image_library.h), which was most of a warm
// render's time.
#include <functional>
#include <span>
#include <string>

#include "io/float_image.h"
#include "io/image_library.h"

namespace vkm {

// The sRGB encoding of a linear value (IEC 61966-2-1), for values in [0, 1].
float srgbEncode(float linear);

// Writes `image` (1 to 4 channels of values in [0, 1], the alpha channel, where `spec` names
// one, unassociated) as an 8- or 16-bit PNG (spec.format UInt8 or UInt16); values are rounded to
// nearest and clamped. spec.text becomes tEXt chunks, but "oiio:ColorSpace" "sRGB" is the sRGB
// chunk. `created` runs once the file exists. Returns "" or libpng's reason.
std::string writePng(const std::string& path, const FloatImage& image, const ImageFileSpec& spec,
                     const std::function<void()>& created);

// Reads an 8-bit PNG in sRGB without alpha (grey, RGB or palette; a gAMA chunk only beside an
// sRGB one; no ICC profile) as linear values (the exact sRGB curve, which the image library's
// decoding is within 2e-5 of), from the file or, with `encoded`, from those bytes. False, `out`
// untouched, for any other file: 16 bits, alpha or tRNS, another colour space, past `limits`, not
// a PNG or unreadable, which the image library then reads (and names the reason it is refused,
// where it is).
bool readPngLinear(const std::string& path, std::span<const unsigned char> encoded, const ImageReadLimits& limits,
                   FloatImage& out);

}  // namespace vkm
