// Scene parsing and validation on the CPU: values, defaults, and every error naming the JSON path.
#include <gtest/gtest.h>

#include <set>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/error.h"
#include "render/dispatch_plan.h"
#include "scene/placement.h"
#include "scene/scene_bounds.h"
#include "scene/scene_loader.h"

namespace vkm {
namespace {

std::string errorOf(const std::string& json) {
  try {
    parseScene(json, "s.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    return e.what();
  }
  return "(no error)";
}

// The speed/accuracy knobs of the quality block, and what a bad value says.
TEST(SceneParser, ReadsQualityKnobs) {
  SceneDesc s = parseScene(R"({"objects": [{"type": "sphere"}], "quality": {"sampler": "sobol", "seed": 12,
    "aa_threshold": 0.1, "aa_samples": 8, "light_cutoff": 0.002, "bvh_width": 2}})", "s.json");
  EXPECT_EQ(s.quality.bvhWidth, 2u);
  EXPECT_EQ(s.quality.sampler, SamplerKind::Sobol);
  EXPECT_EQ(s.quality.seed, 12u);
  EXPECT_EQ(s.quality.aaThreshold, 0.1);
  EXPECT_EQ(s.quality.aaSamples, 8u);
  EXPECT_EQ(s.quality.lightCutoff, 0.002);
  SceneDesc d = parseScene(R"({"objects": [{"type": "sphere"}]})", "s.json");
  EXPECT_EQ(d.quality.sampler, SamplerKind::Stratified);
  EXPECT_EQ(d.quality.aaThreshold, 0.0);
  EXPECT_EQ(d.quality.bvhWidth, 4u);
  EXPECT_NE(errorOf(R"({"quality": {"sampler": "halton"}})").find("/quality/sampler"), std::string::npos);
  for (const char* width : {"3", "8", "1", "\"wide\""})
    EXPECT_NE(errorOf(std::string(R"({"quality": {"bvh_width": )") + width + "}}").find("/quality/bvh_width"),
              std::string::npos)
        << width;
  EXPECT_NE(errorOf(R"({"quality": {"light_cutoff": -1}})").find("/quality/light_cutoff"), std::string::npos);
}

TEST(SceneParser, ReadsFieldsAndDefaults) {
  SceneDesc s = parseScene(R"({"image": {"width": 20, "height": 10, "samples": 4},
    "materials": {"m": {"color": 0.5, "ks": 0.2}},
    "objects": [{"type": "sphere", "radius": 2, "material": "m"}, {"type": "plane"}],
    "lights": [{"type": "point", "position": [1, 2, 3], "attenuation": [1, 0.5, 0.25]}]})", "s.json");
  EXPECT_EQ(s.width, 20u);
  EXPECT_EQ(s.samplesPerPixel, 4u);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[1].color, glm::dvec3(0.5));
  EXPECT_EQ(s.primitives[0].material, 1u);
  EXPECT_EQ(s.primitives[1].material, 0u);  // the default material
  EXPECT_EQ(s.lights[0].attenuation, glm::dvec3(1, 0.5, 0.25));
  EXPECT_TRUE(s.lights[0].castsShadows);
}

TEST(SceneParser, ErrorsNameThePathAndReason) {
  EXPECT_EQ(errorOf(R"({"objects": [{"type": "sphere", "radius": -1}]})"),
            "s.json: /objects/0/radius: must be greater than 0, got -1");
  EXPECT_EQ(errorOf(R"({"camera": {"fov": 180}})"), "s.json: /camera/fov: must be in (0, 180) degrees, got 180");
  EXPECT_EQ(errorOf(R"({"objects": [{"type": "sphere", "radus": 1}]})"),
            "s.json: /objects/0/radus: unknown field; did you mean 'radius'?");
  EXPECT_EQ(errorOf(R"({"objects": [{"type": "sphere", "material": "gren"}], "materials": {"green": {}}})"),
            "s.json: /objects/0/material: unknown material 'gren'; did you mean 'green'?");
  EXPECT_EQ(errorOf(R"({"lights": [{"type": "directional", "direction": [0, 0, 0]}]})"),
            "s.json: /lights/0/direction: a direction must have non-zero length");
  EXPECT_NE(errorOf(R"({"lights": [{"type": "point", "position": [0, 1, 0], "attenuation": [0, 0, 1]}]})")
                .find("s.json: /lights/0/attenuation: a0 + a1*d + a2*d^2 must be positive"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"lights": [{"type": "point", "position": [0, 1, 0], "attenuation": [1, -3, 1]}]})")
                .find("/lights/0/attenuation"),
            std::string::npos);
  EXPECT_EQ(errorOf(R"({"image": {"width": 0}})"), "s.json: /image/width: must be in [1, 32768], got 0");
  EXPECT_EQ(errorOf(R"({"image": {"width": "wide"}})"), "s.json: /image/width: expected an integer, got a string");
  EXPECT_EQ(errorOf(R"({"objects": [{"type": "sphere", "center": [0, 1e999, 0]}]})"),
            "s.json: malformed JSON: number overflow parsing '1e999' (numbers must be finite)");
  EXPECT_EQ(errorOf(R"({"objects": [{"type": "spere"}]})"),
            "s.json: /objects/0/type: unknown object type 'spere'; did you mean 'sphere'?");
  EXPECT_EQ(errorOf(R"({"camera": {"position": [0, 0, 0], "look_at": [0, 0, 0]}})"),
            "s.json: /camera/look_at: must differ from the camera position");
  EXPECT_NE(errorOf("{\n  \"image\": {,}\n}").find("s.json: malformed JSON: parse error at line 2, column"),
            std::string::npos);
}

// The capsule, the newest kind: its fields, their checks, and its place among the kinds' ids.
TEST(SceneParser, ReadsCapsules) {
  SceneDesc s = parseScene(R"({"objects": [{"type": "capsule", "base": [1, 2, 3], "axis": [0, 0, 2], "radius": 0.25,
                                            "height": 0}]})", "s.json");
  ASSERT_EQ(s.primitives.size(), 1u);
  EXPECT_EQ(s.primitives[0].kind, PrimitiveKind::Capsule);
  EXPECT_EQ(s.primitives[0].axis, glm::dvec3(0, 0, 1));  // normalised
  EXPECT_EQ(s.primitives[0].height, 0.0);                // a sphere
  EXPECT_STREQ(primitiveKindName(PrimitiveKind::Capsule), "capsule");
  EXPECT_EQ(errorOf(R"({"objects": [{"type": "capsule", "radius": 0}]})"),
            "s.json: /objects/0/radius: must be greater than 0, got 0");
  EXPECT_EQ(errorOf(R"({"objects": [{"type": "capsule", "height": -1}]})"),
            "s.json: /objects/0/height: must not be negative, got -1");
  EXPECT_EQ(errorOf(R"({"objects": [{"type": "capsule", "top_radius": 1}]})"),
            "s.json: /objects/0/top_radius: unknown field (expected one of: type, material, transform, base, axis, "
            "radius, height)");
  EXPECT_EQ(errorOf(R"({"objects": [{"type": "capsul"}]})"),
            "s.json: /objects/0/type: unknown object type 'capsul'; did you mean 'capsule'?");
}

TEST(Placement, FoldsSimilaritiesIntoWorldSpace) {
  SceneDesc s = parseScene(R"({"objects": [
    {"type": "sphere", "center": [1, 0, 0], "radius": 1, "transform": {"scale": 2, "rotate": [0, 90, 0], "translate": [0, 1, 0]}},
    {"type": "sphere", "radius": 1, "transform": {"scale": [1, 2, 1]}},
    {"type": "box", "size": 2, "transform": {"scale": [1, 3, 1], "translate": [1, 0, 0]}}]})", "s.json");
  PlacedScene placed = placeScene(s);
  ASSERT_EQ(placed.primitives.size(), 3u);
  const PlacedPrimitive& a = placed.primitives[0];
  EXPECT_FALSE(a.objectFromWorld.has_value());
  EXPECT_NEAR(a.record[0].w, 2.0, 1e-12);  // the Sphere record: centre, radius
  EXPECT_NEAR(a.record[0].x, 0.0, 1e-12);  // (1,0,0) rotated 90 about y is (0,0,-1), scaled, moved up
  EXPECT_NEAR(a.record[0].y, 1.0, 1e-12);
  EXPECT_NEAR(a.record[0].z, -2.0, 1e-12);
  EXPECT_TRUE(placed.primitives[1].objectFromWorld.has_value());  // an ellipsoid stays in object space
  EXPECT_FALSE(placed.primitives[2].objectFromWorld.has_value());  // axis-aligned scale keeps an AABB
  EXPECT_NEAR(placed.primitives[2].record[1].y, 3.0, 1e-12);  // the Box record: min, max
}

// Scene bounds come from each kind's extent (scene/kinds/KIND.cpp): the box around its bounding
// sphere, through its transform. A small sphere's bounds are its own, not a unit cube's.
TEST(SceneBounds, EachKindIsBoundedByItsOwnExtent) {
  auto bounds = [](const std::string& object) {
    return sceneBounds(parseScene(R"({"objects": [)" + object + "]}", "s.json"));
  };
  auto expectBox = [](const SceneBounds& b, glm::dvec3 lo, glm::dvec3 hi) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(b.lo[i], lo[i], 1e-12) << i;
      EXPECT_NEAR(b.hi[i], hi[i], 1e-12) << i;
    }
  };
  expectBox(bounds(R"({"type": "sphere", "center": [1, 2, 3], "radius": 0.1})"), {0.9, 1.9, 2.9}, {1.1, 2.1, 3.1});
  expectBox(bounds(R"({"type": "disk", "radius": 0.25})"), glm::dvec3(-0.25), glm::dvec3(0.25));
  // A capsule of radius 0.5 along +y for 2: the sphere of radius 1.5 about (0, 1, 0).
  expectBox(bounds(R"({"type": "capsule", "radius": 0.5, "height": 2})"), {-1.5, -0.5, -1.5}, {1.5, 2.5, 1.5});
  // A cylinder of radius 1 and height 2: about (0, 1, 0), radius sqrt(2); moved by its transform.
  double r = std::sqrt(2.0);
  expectBox(bounds(R"({"type": "cylinder", "height": 2, "transform": {"translate": [5, 0, 0]}})"),
            {5 - r, 1 - r, -r}, {5 + r, 1 + r, r});
  EXPECT_TRUE(bounds(R"({"type": "plane"})").empty);  // unbounded: left out
}

TEST(DispatchPlan, TilesCoverTheImageOnce) {
  DispatchPlan plan = planDispatches({100, 70, 3, 32, 10, 0});
  EXPECT_EQ(plan.passes, 1u);
  uint64_t pixels = 0;
  for (const auto& d : plan.dispatches) pixels += uint64_t(d.width) * d.height;
  EXPECT_EQ(pixels, 100u * 70u);
  EXPECT_EQ(plan.dispatches.size(), 4u * 3u);
  // Scattered, not raster order: the first half of the tiles already reaches the top and bottom rows.
  std::set<uint32_t> rows;
  for (size_t i = 0; i < plan.dispatches.size() / 2; ++i) rows.insert(plan.dispatches[i].y);
  EXPECT_EQ(rows, (std::set<uint32_t>{0, 32, 64}));
  std::set<std::pair<uint32_t, uint32_t>> tiles;
  for (const auto& d : plan.dispatches) tiles.insert({d.x, d.y});
  EXPECT_EQ(tiles.size(), plan.dispatches.size()) << "every tile once";
}

TEST(DispatchPlan, LoopCappedDriversGetSamplePasses) {
  // 10,000 iterations a sample under a 65,535 cap: 5 samples a pass (with headroom), 20 passes.
  DispatchPlan plan = planDispatches({64, 64, 100, 64, 10000, 65535});
  EXPECT_EQ(plan.samplesPerPass, 5u);
  EXPECT_EQ(plan.passes, 20u);
  EXPECT_EQ(plan.dispatches.back().sampleEnd, 100u);
  EXPECT_FALSE(plan.dispatches.back().firstPass);
  EXPECT_THROW(planDispatches({64, 64, 1, 64, 70000, 65535}), Error);
  EXPECT_EQ(driverLoopIterationCap(VK_DRIVER_ID_MESA_LLVMPIPE, "Mesa 22.3.6 (LLVM 15.0.6)"), 65535u);
  EXPECT_EQ(driverLoopIterationCap(VK_DRIVER_ID_MESA_LLVMPIPE, "Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)"), 0u);
}

// Workgroup (x, y) shades block x * rows + y: every block of the tile exactly once, and each of
// `threads` equal contiguous ranges of workgroups (x fastest, as lavapipe hands them out) takes
// blocks from the top and the bottom of the tile alike.
TEST(DispatchPlan, BlockGridSpreadsEachThreadOverTheTile) {
  for (uint32_t threads : {1u, 2u, 3u, 16u})
    for (auto [w, h] : {std::pair{256u, 256u}, std::pair{100u, 70u}, std::pair{8u, 8u}, std::pair{1920u, 1080u}}) {
      BlockGrid g = blockGrid(w, h, threads);
      ASSERT_EQ(g.blocksX, (w + 7) / 8);
      ASSERT_EQ(g.blockCount, g.blocksX * ((h + 7) / 8));
      ASSERT_GE(uint64_t(g.columns) * g.rows, g.blockCount);
      std::vector<int> seen(g.blockCount, 0);
      uint64_t total = uint64_t(g.columns) * g.rows;
      std::vector<uint32_t> firstRow(threads, UINT32_MAX), lastRow(threads, 0);
      for (uint32_t y = 0; y < g.rows; ++y)
        for (uint32_t x = 0; x < g.columns; ++x) {
          uint32_t b = x * g.rows + y;
          if (b >= g.blockCount) continue;
          ++seen[b];
          uint64_t w1 = x + uint64_t(y) * g.columns;  // the workgroup's place in dispatch order
          uint32_t t = uint32_t(w1 * std::min<uint64_t>(threads, total) / total);
          uint32_t row = b / g.blocksX;
          firstRow[t] = std::min(firstRow[t], row), lastRow[t] = std::max(lastRow[t], row);
        }
      for (uint32_t b = 0; b < g.blockCount; ++b) ASSERT_EQ(seen[b], 1) << w << "x" << h << " block " << b;
      uint32_t blockRows = (h + 7) / 8;
      if (g.blockCount >= 8 * threads)
        for (uint32_t t = 0; t < threads; ++t) {
          EXPECT_EQ(firstRow[t], 0u) << threads << " threads, " << w << "x" << h << ", thread " << t;
          EXPECT_EQ(lastRow[t], blockRows - 1) << threads << " threads, " << w << "x" << h << ", thread " << t;
        }
    }
  // Past the grid's x limit the rows grow, in multiples of the threads.
  BlockGrid big = blockGrid(8 * 1000, 8 * 1000, 2, 65535);
  EXPECT_LE(big.columns, 65535u);
  EXPECT_EQ(big.rows % 2, 0u);
  EXPECT_GE(uint64_t(big.columns) * big.rows, 1000000u);
}

}  // namespace
}  // namespace vkm
