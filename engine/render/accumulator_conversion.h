#pragma once
// The frame's accumulator (per pixel: rgb sum, ray count, as floats) to linear RGB.
#include <cstddef>
#include <cstdint>

namespace vkm {

// Scales every pixel's rgb by `scale` (1/spp) into `dst` (3 floats a pixel), replacing any
// non-finite value by 0, and returns the rays counted. Large frames are split over the host's
// threads. On x86 four pixels at a time, with streaming stores: the image is written once and
// not read first (the destination is a recycled frame, far bigger than the caches).
uint64_t convertAccumulator(const float* src, float* dst, size_t pixels, float scale);

}  // namespace vkm
