// HeldArray: an owned array reads and edits like a vector; a borrowed one reads its holder's
// elements in place, keeps the holder alive, and edit() copies them first, leaving the holder's
// as they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <numeric>
#include <vector>

#include "core/held_array.h"

namespace vkm {
namespace {

TEST(HeldArray, OwnedElementsReadAndEditInPlace) {
  LargeArray<uint32_t> a(1000);
  std::iota(a.begin(), a.end(), 0u);
  const uint32_t* first = a.data();
  HeldArray<uint32_t> held(std::move(a));
  EXPECT_FALSE(held.borrowed());
  EXPECT_EQ(held.data(), first);  // moved, not copied
  ASSERT_EQ(held.size(), 1000u);
  EXPECT_EQ(held[999], 999u);
  EXPECT_THROW(held.at(1000), std::out_of_range);
  held.edit()[5] = 77;
  EXPECT_EQ(held.data(), first);
  EXPECT_EQ(held[5], 77u);
}

TEST(HeldArray, BorrowedElementsAreReadInPlaceAndCopiedOnEdit) {
  auto holder = std::make_shared<std::vector<uint32_t>>(100);
  std::iota(holder->begin(), holder->end(), 10u);
  std::weak_ptr<std::vector<uint32_t>> watch = holder;
  HeldArray<uint32_t> held(std::span<const uint32_t>(*holder), holder);
  const uint32_t* inPlace = holder->data();
  holder.reset();  // the array keeps it alive
  ASSERT_FALSE(watch.expired());
  EXPECT_TRUE(held.borrowed());
  EXPECT_EQ(held.data(), inPlace);
  EXPECT_EQ(held[0], 10u);
  HeldArray<uint32_t> copy = held;  // shares the holder
  EXPECT_EQ(copy.data(), inPlace);
  copy.edit()[0] = 1;
  EXPECT_FALSE(copy.borrowed());
  EXPECT_NE(copy.data(), inPlace);
  EXPECT_EQ(copy[0], 1u);
  EXPECT_EQ(copy[99], 109u);
  EXPECT_EQ(held[0], 10u) << "the holder's elements are left as they were";
  held = HeldArray<uint32_t>();
  copy = HeldArray<uint32_t>();
  EXPECT_TRUE(watch.expired());
}

}  // namespace
}  // namespace vkm
