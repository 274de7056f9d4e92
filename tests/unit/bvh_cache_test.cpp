// The BVH disk cache: a tree stored by one build loads back whole and identical, read in place
// (and unchanged when the entry is replaced under it); a corrupt entry,
// or one whose payload is whole but whose tree is not (a child before its parent, a primitive
// twice or outside its leaf, a depth that is not the tree's), is rebuilt, never used; other
// options are other entries.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "cache/disk_cache.h"
#include "mesh/bvh_cache.h"
#include "mesh/mesh_generator.h"

namespace vkm {
namespace {

namespace fs = std::filesystem;

class BvhCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("vkmarch-bvh-cache-" + std::to_string(getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    TriangleMesh mesh = torusKnot(kBvhCacheMinPrimitives + 1000);
    boxes = triangleBoxes(mesh.positions, mesh.triangles);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
  std::vector<Aabb> boxes;
};

void expectSameTree(const Bvh& a, const Bvh& b) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_EQ(std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(BvhNode)), 0);
  EXPECT_EQ(a.primitives, b.primitives);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.maxLeafSize, b.maxLeafSize);
}

TEST_F(BvhCacheTest, EveryQualitysTreeIsWholeOverItsBoxes) {
  for (BvhQuality q : {BvhQuality::Fast, BvhQuality::Balanced, BvhQuality::High}) {
    Bvh bvh = buildBvh(boxes, {.quality = q});
    EXPECT_TRUE(bvhFitsBounds(bvh, boxes)) << int(q);
  }
}

TEST_F(BvhCacheTest, AStoredTreeLoadsBackIdentical) {
  DiskCache cache(dir);
  bool loaded = true;
  Bvh built = buildBvhCached(boxes, {}, cache, loaded);
  EXPECT_FALSE(loaded);
  Bvh again = buildBvhCached(boxes, {}, cache, loaded);
  EXPECT_TRUE(loaded);
  EXPECT_TRUE(again.nodes.borrowed() && again.primitives.borrowed()) << "read in place from the mapped entry";
  expectSameTree(again, built);
  expectSameTree(again, buildBvh(boxes, {}));
  // Another process storing the key again renames a new file over the entry: the loaded tree
  // still reads the one it mapped.
  cache.store("bvh", bvhCacheKey(boxes, {}), packBvh(buildBvh(boxes, {.quality = BvhQuality::Fast})));
  expectSameTree(again, built);
  // Another quality is another entry; a small mesh is never looked up.
  buildBvhCached(boxes, {.quality = BvhQuality::Fast}, cache, loaded);
  EXPECT_FALSE(loaded);
  std::vector<Aabb> few(boxes.begin(), boxes.begin() + 1000);
  buildBvhCached(few, {}, cache, loaded);
  buildBvhCached(few, {}, cache, loaded);
  EXPECT_FALSE(loaded);
  // Without a cache folder nothing is stored or loaded.
  buildBvhCached(boxes, {}, DiskCache(), loaded);
  EXPECT_FALSE(loaded);
}

TEST_F(BvhCacheTest, ACorruptEntryIsRebuilt) {
  DiskCache cache(dir);
  bool loaded = false;
  Bvh built = buildBvhCached(boxes, {}, cache, loaded);
  const fs::path entry = cache.entryPath("bvh", bvhCacheKey(boxes, {}));
  ASSERT_TRUE(fs::exists(entry));
  {
    std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(entry) / 2));
    f.put('\x5a');
  }
  Bvh again = buildBvhCached(boxes, {}, cache, loaded);
  EXPECT_FALSE(loaded);
  expectSameTree(again, built);
  buildBvhCached(boxes, {}, cache, loaded);  // the rebuild was stored again
  EXPECT_TRUE(loaded);
}

// Payloads whose checksum holds but whose tree does not are refused, then rebuilt.
TEST_F(BvhCacheTest, AWholeEntryOfAWrongTreeIsRebuilt) {
  const Bvh good = buildBvh(boxes, {});
  ASSERT_TRUE(bvhFitsBounds(good, boxes));
  size_t interior = 0, leaf = 0;
  while (good.nodes[interior].leaf()) ++interior;
  while (!good.nodes[leaf].leaf()) ++leaf;
  std::vector<Bvh> wrong(4, good);
  wrong[0].nodes.edit()[interior].first = 0;             // a child before its parent (a cycle)
  wrong[1].primitives.edit()[1] = wrong[1].primitives[0];  // a primitive twice, another never
  wrong[2].nodes.edit()[leaf].bounds.max = wrong[2].nodes[leaf].bounds.min;  // a primitive outside its leaf
  wrong[3].depth = good.depth - 1;                        // a stack sized too small
  DiskCache cache(dir);
  const std::string key = bvhCacheKey(boxes, {});
  for (size_t i = 0; i < wrong.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_FALSE(bvhFitsBounds(wrong[i], boxes));
    cache.store("bvh", key, packBvh(wrong[i]));  // as a build would store it
    bool loaded = true;
    Bvh rebuilt = buildBvhCached(boxes, {}, cache, loaded);
    EXPECT_FALSE(loaded);
    expectSameTree(rebuilt, good);
  }
}

}  // namespace
}  // namespace vkm
