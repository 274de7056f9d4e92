// The accumulator's conversion to linear RGB against a plain per-value reference: every size
// (the four-pixel path and its scalar tail, the threaded path), unaligned destinations (the
// scalar path), and non-finite sums, which must come out as 0.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "render/accumulator_conversion.h"

namespace vkm {
namespace {

struct Frame {
  std::vector<float> accumulator;  // rgb sum, ray count
  std::vector<float> expected;
  uint64_t rays = 0;
};

Frame randomFrame(size_t pixels, float scale, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-1e3f, 1e3f);
  std::uniform_int_distribution<int> count(0, 5000), special(0, 40);
  const float specials[] = {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::max()};
  Frame f;
  for (size_t p = 0; p < pixels; ++p) {
    for (int ch = 0; ch < 3; ++ch) {
      int s = special(rng);
      float v = s < 4 ? specials[s] : value(rng);
      f.accumulator.push_back(v);
      float scaled = v * scale;
      f.expected.push_back(std::isfinite(scaled) ? scaled : 0.0f);
    }
    int n = count(rng);
    f.accumulator.push_back(float(n));
    f.rays += uint64_t(n);
  }
  return f;
}

TEST(AccumulatorConversion, MatchesThePlainConversionAtEverySizeAndAlignment) {
  for (size_t pixels : {0u, 1u, 3u, 4u, 5u, 7u, 1023u, 65536u + 4u, 200003u}) {
    for (size_t offset : {0u, 1u}) {  // 1: a destination off the 16-byte grid
      SCOPED_TRACE("pixels " + std::to_string(pixels) + ", destination offset " + std::to_string(offset));
      Frame f = randomFrame(pixels, 0.25f, uint32_t(pixels));
      std::vector<float> out(pixels * 3 + offset, -7.0f);
      uint64_t rays = convertAccumulator(f.accumulator.data(), out.data() + offset, pixels, 0.25f);
      EXPECT_EQ(rays, f.rays);
      size_t wrong = 0;
      for (size_t i = 0; i < pixels * 3; ++i) wrong += out[offset + i] == f.expected[i] ? 0 : 1;
      EXPECT_EQ(wrong, 0u) << "values differing from the plain conversion";
      if (offset) EXPECT_EQ(out[0], -7.0f) << "wrote before the destination";
    }
  }
}

TEST(AccumulatorConversion, OverflowOnScalingBecomesZeroNotInfinity) {
  std::vector<float> acc = {3e38f, -3e38f, 1.0f, 1.0f, 2e38f, 2e38f, 2e38f, 2.0f,
                            1.0f, 2.0f, 3.0f, 3.0f, 4.0f, 5.0f, 6.0f, 4.0f};
  std::vector<float> out(12, -1.0f);
  EXPECT_EQ(convertAccumulator(acc.data(), out.data(), 4, 2.0f), 10u);
  const std::vector<float> expected = {0, 0, 2, 0, 0, 0, 2, 4, 6, 8, 10, 12};
  EXPECT_EQ(out, expected);
}

}  // namespace
}  // namespace vkm
