// LargeArray: big arrays start on a 2 MB boundary (any host-import alignment a driver asks), small
// ones come from malloc, a freed big block is handed to the next array of its size, and what is written survives growth and copies.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "core/large_array.h"

namespace vkm {
namespace {

TEST(LargeArray, BigArraysAre2MbAligned) {
  LargeArray<uint64_t> big(size_t(1) << 20);  // 8 MB
  EXPECT_EQ(reinterpret_cast<uintptr_t>(big.data()) % (uintptr_t(2) << 20), 0u);
  LargeArray<uint64_t> small(16);
  ASSERT_NE(small.data(), nullptr);
}

TEST(LargeArray, AFreedBlockServesTheNextArrayOfItsSize) {
  const size_t before = largeArrayPoolBytes();
  // Earlier tests in this process may have filled the pool (ctest runs each test alone).
  if (before + (size_t(28) << 20) > kLargeArrayPoolBytes) GTEST_SKIP() << "the pool is full already";
  void* first = nullptr;
  {
    LargeArray<uint32_t> a(3'000'000);  // 12 MB
    first = a.data();
    a[0] = 1;
  }
  EXPECT_EQ(largeArrayPoolBytes(), before + (size_t(12) << 20));
  LargeArray<uint32_t> b(2'900'000);  // rounds to the same 12 MB
  EXPECT_EQ(b.data(), first);
  EXPECT_EQ(largeArrayPoolBytes(), before);
  LargeArray<uint32_t> c(4'000'000);  // 16 MB: another block
  EXPECT_NE(c.data(), first);
  // The pool holds no more than its bound: past it, blocks go back to the system.
  std::vector<void*> blocks;
  for (size_t held = 0; held <= kLargeArrayPoolBytes; held += size_t(64) << 20)
    blocks.push_back(allocateLargeArray(size_t(64) << 20));
  for (void* p : blocks) freeLargeArray(p, size_t(64) << 20);
  EXPECT_LE(largeArrayPoolBytes(), kLargeArrayPoolBytes);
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
