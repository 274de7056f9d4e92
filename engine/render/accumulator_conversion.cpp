#include "render/accumulator_conversion.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <functional>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/threads.h"

namespace vkm {
namespace {

uint64_t convertScalar(const float* src, float* dst, size_t begin, size_t end, float scale) {
  uint64_t rays = 0;
  for (size_t p = begin; p < end; ++p) {
    for (int ch = 0; ch < 3; ++ch) {
      float v = src[p * 4 + ch] * scale;
      dst[p * 3 + ch] = v - v == 0.0f ? v : 0.0f;  // false for NaN and Inf: never write one
    }
    rays += static_cast<uint32_t>(static_cast<int32_t>(src[p * 4 + 3]));  // exact: counts stay below 2^24
  }
  return rays;
}

#if defined(__SSE2__)
// Four pixels (RGBA RGBA RGBA RGBA) to RGB RGB RGB RGB in three streaming stores; `dst` is 16-byte
// aligned where `begin` is a multiple of 4 (the frame's memory is).
uint64_t convertFours(const float* src, float* dst, size_t begin, size_t end, float scale) {
  const __m128 s = _mm_set1_ps(scale), zero = _mm_setzero_ps();
  __m128i rays = _mm_setzero_si128();
  auto finite = [&](__m128 v) {
    v = _mm_mul_ps(v, s);
    return _mm_and_ps(v, _mm_cmpeq_ps(_mm_sub_ps(v, v), zero));  // 0 for NaN and Inf
  };
  size_t p = begin;
  for (; p + 4 <= end; p += 4) {
    const float* in = src + p * 4;
    __m128 p0 = _mm_loadu_ps(in), p1 = _mm_loadu_ps(in + 4), p2 = _mm_loadu_ps(in + 8), p3 = _mm_loadu_ps(in + 12);
    __m128 alpha = _mm_shuffle_ps(_mm_unpackhi_ps(p0, p1), _mm_unpackhi_ps(p2, p3), _MM_SHUFFLE(3, 2, 3, 2));
    __m128i counts = _mm_cvttps_epi32(alpha);  // exact: counts stay below 2^24
    rays = _mm_add_epi64(rays, _mm_add_epi64(_mm_unpacklo_epi32(counts, _mm_setzero_si128()),
                                             _mm_unpackhi_epi32(counts, _mm_setzero_si128())));
    p0 = finite(p0), p1 = finite(p1), p2 = finite(p2), p3 = finite(p3);
    float* out = dst + p * 3;
    _mm_stream_ps(out, _mm_shuffle_ps(p0, _mm_shuffle_ps(p0, p1, _MM_SHUFFLE(0, 0, 2, 2)), _MM_SHUFFLE(2, 0, 1, 0)));
    _mm_stream_ps(out + 4, _mm_shuffle_ps(p1, p2, _MM_SHUFFLE(1, 0, 2, 1)));
    _mm_stream_ps(out + 8, _mm_shuffle_ps(_mm_shuffle_ps(p2, p3, _MM_SHUFFLE(0, 0, 2, 2)), p3, _MM_SHUFFLE(2, 1, 2, 0)));
  }
  _mm_sfence();  // this thread's streaming stores are seen before the frame is handed on
  alignas(16) uint64_t lanes[2];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), rays);
  return lanes[0] + lanes[1] + convertScalar(src, dst, p, end, scale);
}
#endif

uint64_t convertRange(const float* src, float* dst, size_t begin, size_t end, float scale) {
#if defined(__SSE2__)
  if (begin % 4 == 0 && reinterpret_cast<uintptr_t>(dst) % 16 == 0) return convertFours(src, dst, begin, end, scale);
#endif
  return convertScalar(src, dst, begin, end, scale);
}

}  // namespace

uint64_t convertAccumulator(const float* src, float* dst, size_t pixels, float scale) {
  uint64_t rays = 0;
  if (pixels < (size_t(1) << 16) || threadCount() == 1) {
    rays = convertRange(src, dst, 0, pixels, scale);
  } else {
    // In the host's TBB threads (none started a frame); chunks of 2^15 pixels keep `dst` aligned.
    inHostThreads([&] {
      rays = tbb::parallel_reduce(
          tbb::blocked_range<size_t>(0, pixels, 1 << 15), uint64_t(0),
          [&](const tbb::blocked_range<size_t>& r, uint64_t sum) { return sum + convertRange(src, dst, r.begin(), r.end(), scale); },
          std::plus<uint64_t>());
    });
  }
  return rays;
}

}  // namespace vkm
