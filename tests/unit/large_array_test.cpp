// LargeArray: big arrays start on a huge-page boundary (where transparent huge pages apply), small
// ones come from malloc, and what is written survives growth and copies.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>

#include "core/large_array.h"

namespace vkm {
namespace {

TEST(LargeArray, BigArraysAreHugePageAligned) {
  LargeArray<uint64_t> big(size_t(1) << 20);  // 8 MB
  EXPECT_EQ(reinterpret_cast<uintptr_t>(big.data()) % (uintptr_t(2) << 20), 0u);
  LargeArray<uint64_t> small(16);
  ASSERT_NE(small.data(), nullptr);
}

TEST(LargeArray, WrittenElementsSurviveGrowthAndCopies) {
  LargeArray<uint32_t> a;
  for (uint32_t i = 0; i < 3'000'000; ++i) a.push_back(i * 7u);  // reallocates across the 4 MB line
  LargeArray<uint32_t> b = a;
  ASSERT_EQ(b.size(), 3'000'000u);
  for (uint32_t i = 0; i < b.size(); i += 997) ASSERT_EQ(b[i], i * 7u) << i;
  b.resize(4'000'000);  // the new elements are unconstructed: write them, then read
  std::iota(b.begin() + 3'000'000, b.end(), 0u);
  EXPECT_EQ(b[3'999'999], 999'999u);
  EXPECT_EQ(b[2'999'999], 2'999'999u * 7u);
}

}  // namespace
}  // namespace vkm
