// The BVH builder (invariants over every quality, degenerate inputs) and the procedural meshes
// (closed, consistently wound, outward, the requested size), on the CPU.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "mesh/bvh.h"
#include "mesh/mesh_generator.h"

namespace vkm {
namespace {

// Every primitive in exactly one leaf; every node's box holds its children's (leaves: their
// primitives'); leaves within the size limit; the depth what the builder reports.
void checkInvariants(const Bvh& bvh, const std::vector<Aabb>& boxes, uint32_t maxLeaf) {
  std::vector<int> seen(boxes.size(), 0);
  std::vector<uint32_t> stack = {0}, depth = {1};
  uint32_t deepest = 0;
  size_t visited = 0;
  while (!stack.empty()) {
    uint32_t i = stack.back(), d = depth.back();
    stack.pop_back();
    depth.pop_back();
    ++visited;
    deepest = std::max(deepest, d);
    const BvhNode& n = bvh.nodes.at(i);
    if (n.leaf()) {
      ASSERT_LE(n.count, maxLeaf);
      for (uint32_t k = n.first; k < n.first + n.count; ++k) {
        uint32_t p = bvh.primitives.at(k);
        ++seen.at(p);
        ASSERT_TRUE(n.bounds.contains(boxes[p])) << "leaf " << i << " primitive " << p;
      }
    } else {
      for (uint32_t c : {n.first, n.first + 1}) {
        ASSERT_TRUE(n.bounds.contains(bvh.nodes.at(c).bounds)) << "node " << i << " child " << c;
        stack.push_back(c);
        depth.push_back(d + 1);
      }
    }
  }
  for (size_t p = 0; p < seen.size(); ++p) ASSERT_EQ(seen[p], 1) << "primitive " << p;
  EXPECT_EQ(visited, bvh.nodes.size()) << "every node reachable, none twice";
  EXPECT_EQ(deepest, bvh.depth);
}

TEST(Bvh, InvariantsHoldForEveryQuality) {
  TriangleMesh knot = torusKnot(30000);
  std::vector<Aabb> boxes = triangleBoxes(knot.positions, knot.triangles);
  double previousCost = 1e30;
  for (BvhQuality q : {BvhQuality::Fast, BvhQuality::Balanced, BvhQuality::High}) {
    Bvh bvh = buildBvh(boxes, {q, 0});
    checkInvariants(bvh, boxes, kBvhMaxLeafSize);
    double cost = sahCost(bvh);
    EXPECT_LT(cost, previousCost * 1.02) << "higher quality, no worse tree";
    previousCost = cost;
  }
}

// Threads change how fast a tree is built, never the tree: the parallel builds (parallel
// binning of big nodes, subtrees as tasks, each in a block of nodes of its own, packed after)
// give the serial build's nodes and primitive order exactly.
TEST(Bvh, ParallelBuildsEqualSerialOnes) {
  TriangleMesh knot = torusKnot(200000);  // big enough for parallel binning (64K) and subtrees (4K)
  std::vector<Aabb> boxes = triangleBoxes(knot.positions, knot.triangles);
  for (BvhQuality q : {BvhQuality::Fast, BvhQuality::Balanced, BvhQuality::High}) {
    Bvh serial = buildBvh(boxes, {q, 1});
    for (uint32_t threads : {2u, 4u}) {
      Bvh parallel = buildBvh(boxes, {q, threads});
      ASSERT_EQ(parallel.nodes.size(), serial.nodes.size()) << int(q) << " on " << threads << " threads";
      EXPECT_EQ(parallel.primitives, serial.primitives);
      EXPECT_EQ(parallel.depth, serial.depth);
      for (size_t i = 0; i < serial.nodes.size(); ++i) {
        const BvhNode &a = serial.nodes[i], &b = parallel.nodes[i];
        ASSERT_TRUE(a.first == b.first && a.count == b.count && a.bounds.min == b.bounds.min &&
                    a.bounds.max == b.bounds.max)
            << "node " << i << ", quality " << int(q) << ", " << threads << " threads";
      }
    }
  }
}

// The Morton build (quality fast) on points that share codes: leaves within the limit, every
// primitive once, and a depth the GPU stack holds even when 2^16 boxes sit in one place.
TEST(Bvh, MortonBuildSplitsSharedCodesByCount) {
  std::vector<Aabb> boxes;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 30000; ++i) {
    glm::vec3 p(u(rng), u(rng), u(rng));
    Aabb b;
    b.grow(p);
    b.grow(p + 0.001f);
    boxes.push_back(b);
  }
  Aabb same;
  same.grow(glm::vec3(0.5f));
  same.grow(glm::vec3(0.5f + 1e-7f));
  boxes.insert(boxes.end(), 1 << 16, same);
  Bvh bvh = buildBvh(boxes, {BvhQuality::Fast, 0});
  checkInvariants(bvh, boxes, kBvhMaxLeafSize);
  EXPECT_LE(bvh.depth, 64u) << "the traversal stack's size (VKM_BVH_STACK_SIZE)";
}

TEST(Bvh, DegenerateInputs) {
  // One primitive; many with one centroid (no split plane: split by count); leaves of one.
  std::vector<Aabb> one(1);
  one[0].grow(glm::vec3(0));
  one[0].grow(glm::vec3(1));
  Bvh single = buildBvh(one);
  ASSERT_EQ(single.nodes.size(), 1u);
  EXPECT_TRUE(single.nodes[0].leaf());
  std::vector<Aabb> same(100, one[0]);
  Bvh stacked = buildBvh(same);
  checkInvariants(stacked, same, kBvhMaxLeafSize);
  Bvh ones = buildBvh(same, {BvhQuality::Balanced, 0, 1});
  checkInvariants(ones, same, 1);
}

// Closed, manifold and consistently wound: every directed edge appears once and its reverse once.
void checkClosed(const TriangleMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, count] : edges) {
    ASSERT_EQ(count, 1) << "edge " << e.first << "-" << e.second << " twice the same way";
    ASSERT_EQ(edges.count({e.second, e.first}), 1u) << "edge " << e.first << "-" << e.second << " is open";
  }
  // Counter-clockwise from outside: the face normal agrees with the vertex normals.
  for (const glm::uvec3& t : mesh.triangles) {
    glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
    glm::vec3 face = glm::cross(b - a, c - a);
    ASSERT_GT(glm::dot(face, mesh.normals[t.x] + mesh.normals[t.y] + mesh.normals[t.z]), 0.0f);
  }
}

TEST(MeshGenerator, IcosphereAndTorusKnotAreClosedAndOutward) {
  TriangleMesh ball = icosphere(3, 2.0);
  EXPECT_EQ(ball.triangles.size(), 20u * 64u);
  checkClosed(ball);
  for (const glm::vec3& p : ball.positions) EXPECT_NEAR(glm::length(p), 2.0f, 1e-5f);
  for (uint64_t n : {1000ull, 100000ull, 1000000ull}) {
    TriangleMesh knot = torusKnot(n);
    EXPECT_NEAR(double(knot.triangles.size()), double(n), 0.01 * double(n)) << n;
    if (n <= 100000) checkClosed(knot);
  }
}

}  // namespace
}  // namespace vkm
