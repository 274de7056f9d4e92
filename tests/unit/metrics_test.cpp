// Error metrics against values computed by hand on small synthetic images; the worst-region
// search; the Pareto front and the picks that --max-error and --budget-ms make.
#include <gtest/gtest.h>

#include <cmath>

#include "accuracy/image_metrics.h"
#include "accuracy/trade.h"

namespace vkm {
namespace {

RenderedImage constant(uint32_t w, uint32_t h, float v) {
  RenderedImage image;
  image.width = w;
  image.height = h;
  image.rgb.assign(size_t(w) * h * 3, v);
  return image;
}

// A 10 x 10 reference of 0.5; the test differs by +0.15 in the red channel of pixel 0 and by
// -0.02 in every channel of pixels 1..4.
TEST(ImageMetrics, MatchHandComputedValues) {
  RenderedImage ref = constant(10, 10, 0.5f), test = ref;
  test.rgb[0] += 0.15f;
  for (int p = 1; p <= 4; ++p)
    for (int c = 0; c < 3; ++c) test.rgb[size_t(p) * 3 + c] -= 0.02f;
  ImageMetrics m = compareImages(test, ref);
  const double n = 300;  // values
  double squared = 0.0225 + 12 * 0.0004;
  EXPECT_EQ(m.pixels, 100u);
  EXPECT_NEAR(m.rmse, std::sqrt(squared / n), 1e-6);
  EXPECT_NEAR(m.psnr, 10 * std::log10(n / squared), 1e-3);
  EXPECT_NEAR(m.relMse, squared / (0.25 + 0.01) / n, 1e-7);
  EXPECT_NEAR(m.meanAbs, (0.15 + 12 * 0.02) / n, 1e-7);
  EXPECT_NEAR(m.maxAbs, 0.15, 1e-6);
  EXPECT_DOUBLE_EQ(m.over1e3, 0.05);  // 5 of 100 pixels
  EXPECT_DOUBLE_EQ(m.over1e2, 0.05);
  EXPECT_DOUBLE_EQ(m.over1e1, 0.01);  // pixel 0 alone
  // 99.9th percentile of 100 pixel errors: the largest.
  EXPECT_NEAR(m.p999, 0.15, 1e-6);
  EXPECT_DOUBLE_EQ(metricValue(m, "rmse"), m.rmse);
  EXPECT_DOUBLE_EQ(metricValue(m, "p999"), m.p999);
}

TEST(ImageMetrics, EqualImagesHaveNoError) {
  RenderedImage a = constant(8, 8, 0.25f);
  ImageMetrics m = compareImages(a, a);
  EXPECT_EQ(m.rmse, 0.0);
  EXPECT_TRUE(std::isinf(m.psnr));
  EXPECT_EQ(m.yee, 0.0);
  EXPECT_EQ(m.over1e3, 0.0);
}

// Yee's metric tells visible noise apart and ignores invisible noise.
TEST(ImageMetrics, YeeSeesVisibleChangesOnly) {
  RenderedImage ref = constant(64, 64, 0.2f), faint = ref, noisy = ref;
  uint32_t state = 12345;
  auto next = [&] { return float((state = state * 1664525u + 1013904223u) >> 8) / 16777216.0f; };
  for (size_t i = 0; i < faint.rgb.size(); ++i) faint.rgb[i] += 1e-5f * next();
  for (uint32_t y = 16; y < 48; ++y)
    for (uint32_t x = 16; x < 48; ++x)
      for (int c = 0; c < 3; ++c) noisy.rgb[(size_t(y) * 64 + x) * 3 + c] += 0.6f * next();
  EXPECT_EQ(compareImages(faint, ref).yee, 0.0);
  double seen = compareImages(noisy, ref).yee;
  EXPECT_GT(seen, 0.05);
  EXPECT_LE(seen, 0.25 + 0.05);  // within the noisy quarter (and its edge)
}

TEST(ImageMetrics, DifferentSizesAreAnError) {
  EXPECT_ANY_THROW(compareImages(constant(4, 4, 0), constant(4, 5, 0)));
  EXPECT_ANY_THROW(metricValue({}, "nonsense"));
}

TEST(ImageMetrics, WorstRegionsFindTheErrorsWorstFirst) {
  std::vector<float> errors(64 * 32, 0.0f);
  auto blob = [&](uint32_t x0, uint32_t y0, float e) {
    for (uint32_t y = y0; y < y0 + 4; ++y)
      for (uint32_t x = x0; x < x0 + 4; ++x) errors[size_t(y) * 64 + x] = e;
  };
  blob(40, 20, 0.5f);
  blob(4, 4, 0.2f);
  std::vector<Region> r = worstRegions(errors, 64, 32, 8, 2);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0].squaredError, 16 * 0.25, 1e-6);
  EXPECT_TRUE(r[0].x <= 40 && r[0].x + 8 >= 44 && r[0].y <= 20 && r[0].y + 8 >= 24);
  EXPECT_NEAR(r[1].squaredError, 16 * 0.04, 1e-6);
  EXPECT_TRUE(r[1].x <= 4 && r[1].x + 8 >= 8);
}

TradePoint point(const std::string& label, double ms, double rmse) {
  TradePoint p;
  p.label = label;
  p.dispatchMs = ms;
  p.error.rmse = rmse;
  return p;
}

TEST(TradeFront, ParetoAndPicks) {
  std::vector<TradePoint> points{point("a", 1, 0.1), point("b", 2, 0.05), point("c", 3, 0.06), point("d", 8, 0.01),
                                 point("e", 8, 0.02)};
  markPareto(points, "rmse");
  EXPECT_TRUE(points[0].pareto);
  EXPECT_TRUE(points[1].pareto);
  EXPECT_FALSE(points[2].pareto);  // b is faster and more accurate
  EXPECT_TRUE(points[3].pareto);
  EXPECT_FALSE(points[4].pareto);  // as fast as d, less accurate
  EXPECT_EQ(fastestWithin(points, "rmse", 0.06)->label, "b");
  EXPECT_EQ(fastestWithin(points, "rmse", 0.01)->label, "d");
  EXPECT_EQ(fastestWithin(points, "rmse", 0.001), nullptr);
  EXPECT_EQ(mostAccurateWithin(points, "rmse", 5)->label, "b");
  EXPECT_EQ(mostAccurateWithin(points, "rmse", 0.5), nullptr);
}

}  // namespace
}  // namespace vkm
