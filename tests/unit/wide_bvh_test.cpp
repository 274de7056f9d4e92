// The 4-wide BVH (mesh/bvh_wide.h) and its quantised GPU nodes (gpu/wide_node.h), on the CPU:
// the collapse keeps every leaf once and bounds the traversal stack it reports, and every
// quantised box holds its child's box at any scale, however tiny, huge, flat or far from 0.
#include <gtest/gtest.h>

#include <bit>
#include <random>

#include "core/threads.h"
#include "gpu/wide_node.h"
#include "mesh/bvh.h"
#include "mesh/bvh_wide.h"
#include "mesh/mesh_generator.h"

namespace vkm {
namespace {

// The largest stack a walk of `wide` can hold: at each node every interior child but one is
// pushed, and a child is entered with its parent's stack plus those pushes.
uint32_t walkStackBound(const WideBvh& wide, const Bvh& binary, uint32_t node, uint32_t held) {
  const WideBvhNode& n = wide.nodes[node];
  uint32_t interior = 0;
  for (uint32_t c = 0; c < n.count; ++c) interior += n.wide[c] != kWideLeafChild;
  uint32_t pushed = interior ? interior - 1 : 0, most = held + pushed;
  for (uint32_t c = 0; c < n.count; ++c) {
    if (n.wide[c] == kWideLeafChild) {
      EXPECT_TRUE(binary.nodes[n.binary[c]].leaf());
      continue;
    }
    EXPECT_FALSE(binary.nodes[n.binary[c]].leaf());
    most = std::max(most, walkStackBound(wide, binary, n.wide[c], held + pushed));
  }
  return most;
}

// Every quality on 30K triangles (collapsed serially), and 300K triangles (the top serially,
// subtrees in parallel, stitched together).
TEST(WideBvh, CollapseKeepsEveryLeafOnceAndBoundsTheStack) {
  TriangleMesh small = torusKnot(30000), big = torusKnot(300000);
  std::vector<Aabb> smallBoxes = triangleBoxes(small.positions, small.triangles);
  std::vector<Aabb> bigBoxes = triangleBoxes(big.positions, big.triangles);
  const std::pair<const std::vector<Aabb>*, BvhQuality> cases[] = {{&smallBoxes, BvhQuality::Fast},
                                                                   {&smallBoxes, BvhQuality::Balanced},
                                                                   {&smallBoxes, BvhQuality::High},
                                                                   {&bigBoxes, BvhQuality::Balanced}};
  for (const auto& [boxes, q] : cases) {
    SCOPED_TRACE(std::to_string(boxes->size()) + " triangles, quality " + std::to_string(int(q)));
    Bvh binary = buildBvh(*boxes, {q, 0});
    WideBvh wide = collapseToWide(binary);
    std::vector<int> leafSeen(binary.nodes.size(), 0);
    size_t referenced = 0, fourWay = 0;
    for (const WideBvhNode& n : wide.nodes) {
      ASSERT_GE(n.count, 2u);
      ASSERT_LE(n.count, kWideBvhArity);
      fourWay += n.count == 4;
      for (uint32_t c = 0; c < n.count; ++c) {
        if (n.wide[c] == kWideLeafChild) {
          ++leafSeen.at(n.binary[c]);
        } else {
          ++referenced;
          ASSERT_LT(n.wide[c], wide.nodes.size());
        }
      }
    }
    EXPECT_EQ(referenced + 1, wide.nodes.size()) << "every wide node but the root is some node's child, once";
    size_t leaves = 0;
    for (size_t i = 0; i < binary.nodes.size(); ++i) {
      if (!binary.nodes[i].leaf()) continue;
      ++leaves;
      EXPECT_EQ(leafSeen[i], 1) << "binary leaf " << i;
    }
    EXPECT_GT(leaves, 1000u);
    // An interior child is opened while there is room, so a node of fewer than four children
    // has only leaves; and each wide node takes 1 to 3 of the binary tree's interior nodes.
    size_t interior = (binary.nodes.size() - 1) / 2, opened = 0;
    for (const WideBvhNode& n : wide.nodes) {
      uint32_t leafChildren = 0;
      for (uint32_t c = 0; c < n.count; ++c) leafChildren += n.wide[c] == kWideLeafChild;
      if (n.count < 4) EXPECT_EQ(leafChildren, n.count) << "a node with room and an interior child";
      opened += n.count - 1;
    }
    EXPECT_EQ(opened, interior) << "every binary interior node opened once";
    EXPECT_GT(fourWay * 3, wide.nodes.size()) << "at least a third of the nodes full";
    EXPECT_EQ(walkStackBound(wide, binary, 0, 0), wide.maxStack);
    EXPECT_LT(wide.depth, binary.depth);
    // The same nodes on one thread.
    setThreadCount(1);
    WideBvh one = collapseToWide(binary);
    setThreadCount(0);
    ASSERT_EQ(one.nodes.size(), wide.nodes.size());
    for (size_t i = 0; i < one.nodes.size(); ++i) {
      ASSERT_EQ(one.nodes[i].count, wide.nodes[i].count) << "node " << i;
      ASSERT_EQ(one.nodes[i].binary, wide.nodes[i].binary) << "node " << i;
      ASSERT_EQ(one.nodes[i].wide, wide.nodes[i].wide) << "node " << i;
    }
    EXPECT_EQ(one.maxStack, wide.maxStack);
    EXPECT_EQ(one.depth, wide.depth);
  }
}

TEST(WideBvh, ALeafRootIsOneChild) {
  std::vector<Aabb> boxes(1);
  boxes[0].grow(glm::vec3(0)), boxes[0].grow(glm::vec3(0.5f));
  Bvh binary = buildBvh(boxes);
  ASSERT_TRUE(binary.nodes[0].leaf());
  WideBvh wide = collapseToWide(binary);
  ASSERT_EQ(wide.nodes.size(), 1u);
  EXPECT_EQ(wide.nodes[0].count, 1u);
  EXPECT_EQ(wide.nodes[0].wide[0], kWideLeafChild);
  EXPECT_EQ(wide.maxStack, 0u);
}

// Random children at scales from 1e-30 to 1e30, offsets up to 1e7 (where a float step is 1),
// flat and point boxes: each dequantised box holds its child, and is tight (within 2 of the
// node's 255 steps of the child on each side, a step rounding aside).
TEST(WideBvh, QuantisedBoxesHoldTheirChildrenAtEveryScale) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  size_t checked = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    double scale = std::pow(10.0, -30 + 60 * u(rng)), offset = (u(rng) - 0.5) * 2e7 * (trial % 3 == 0);
    uint32_t count = 1 + trial % 4;
    std::vector<Aabb> children(count);
    for (Aabb& b : children) {
      glm::vec3 lo, hi;
      for (int a = 0; a < 3; ++a) {
        lo[a] = float(offset + scale * (u(rng) - 0.5));
        hi[a] = trial % 7 == 0 ? lo[a] : float(double(lo[a]) + scale * u(rng) * u(rng));  // flat: a point
      }
      b.grow(lo), b.grow(hi);
    }
    std::vector<uint32_t> refs(count);
    for (uint32_t c = 0; c < count; ++c) refs[c] = 100 + c;
    gpu::WideNode node = gpu::quantiseWideNode(children, refs);
    Aabb all;
    for (const Aabb& b : children) all.grow(b);
    for (uint32_t c = 0; c < count; ++c) {
      Aabb q = gpu::dequantisedBox(node, c);
      ASSERT_TRUE(q.contains(children[c])) << "trial " << trial << " child " << c;
      for (int a = 0; a < 3; ++a) {
        double step = std::ldexp(1.0, int((std::bit_cast<uint32_t>(node.origin.w) >> (8 * a)) & 255u) - 127);
        double extent = double(all.max[a]) - double(all.min[a]);
        EXPECT_LE(step, std::max(extent / 255.0 * 2.0, std::ldexp(1.0, -126)) * 1.0000001) << "trial " << trial;
        EXPECT_LE(double(children[c].min[a]) - double(q.min[a]), 2 * step) << "trial " << trial;
        EXPECT_LE(double(q.max[a]) - double(children[c].max[a]), 2 * step) << "trial " << trial;
      }
      ++checked;
    }
    const float* w = &node.children.x;
    for (uint32_t c = 0; c < 4; ++c)
      EXPECT_EQ(std::bit_cast<uint32_t>(w[c]), c < count ? 100 + c : VKM_BVH_EMPTY);
  }
  EXPECT_EQ(checked, 10000u);
  // Children spanning float's whole range: the node's extent overflows float, its boxes still hold.
  Aabb far[2];
  far[0].grow(glm::vec3(-3e38f)), far[0].grow(glm::vec3(-1e38f));
  far[1].grow(glm::vec3(1e38f)), far[1].grow(glm::vec3(3e38f));
  const uint32_t farRefs[2] = {1, 2};
  gpu::WideNode node = gpu::quantiseWideNode(far, farRefs);
  for (uint32_t c = 0; c < 2; ++c) EXPECT_TRUE(gpu::dequantisedBox(node, c).contains(far[c])) << "child " << c;
}

}  // namespace
}  // namespace vkm
