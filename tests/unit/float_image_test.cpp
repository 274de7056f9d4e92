// The engine's own compositing on FloatImages (heat maps' borders, contact sheets, letterboxed
// video frames): regions and pastes are clipped to the target, never written past it.
#include <gtest/gtest.h>

#include "io/float_image.h"

namespace vkm {
namespace {

TEST(FloatImage, FillRegionIsClippedToTheImage) {
  FloatImage image(4, 3, 2, 0.5f);
  fillRegion(image, -2, 2, 1, 7, {1, 2, 0, 0});
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      bool inside = x < 2 && y >= 1;
      EXPECT_EQ(image.at(x, y)[0], inside ? 1.0f : 0.5f) << x << "," << y;
      EXPECT_EQ(image.at(x, y)[1], inside ? 2.0f : 0.5f) << x << "," << y;
    }
  fillRegion(image, 3, 1, 0, 3, {9, 9, 9, 9});  // empty: nothing changes
  EXPECT_EQ(image.at(2, 0)[0], 0.5f);
}

TEST(FloatImage, PasteIsClippedOnEverySide) {
  FloatImage source(3, 2, 1);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) *source.at(x, y) = float(10 * y + x + 1);
  for (int ox = -3; ox <= 5; ++ox)
    for (int oy = -2; oy <= 4; ++oy) {
      FloatImage target(4, 3, 1);
      pasteImage(target, ox, oy, source);
      for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x) {
          int sx = x - ox, sy = y - oy;
          float want = sx >= 0 && sx < 3 && sy >= 0 && sy < 2 ? float(10 * sy + sx + 1) : 0.0f;
          EXPECT_EQ(*target.at(x, y), want) << "offset " << ox << "," << oy << " at " << x << "," << y;
        }
    }
}

TEST(FloatImage, PasteRefusesAnotherChannelCount) {
  FloatImage rgb(2, 2, 3), grey(1, 1, 1);
  EXPECT_THROW(pasteImage(rgb, 0, 0, grey), std::exception);
}

}  // namespace
}  // namespace vkm
