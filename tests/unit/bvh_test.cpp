// The BVH builder (invariants over every quality, degenerate inputs) and the procedural meshes
// (closed, consistently wound, outward, the requested size), on the CPU.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "mesh/bvh.h"
#include "mesh/mesh_generator.h"

namespace vkm {
namespace {

std::vector<Aabb> triangleBoxes(const TriangleMesh& mesh) {
  std::vector<Aabb> boxes(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) boxes[t].grow(mesh.positions[mesh.triangles[t][k]]);
  return boxes;
}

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
  std::vector<Aabb> boxes = triangleBoxes(knot);
  double previousCost = 1e30;
  for (BvhQuality q : {BvhQuality::Fast, BvhQuality::Balanced, BvhQuality::High}) {
    Bvh bvh = buildBvh(boxes, {q, 0});
    checkInvariants(bvh, boxes, kBvhMaxLeafSize);
    double cost = sahCost(bvh);
    EXPECT_LT(cost, previousCost * 1.02) << "higher quality, no worse tree";
    previousCost = cost;
  }
  // Single-threaded and parallel builds make trees of the same quality.
  Bvh serial = buildBvh(boxes, {BvhQuality::Balanced, 1}), parallel = buildBvh(boxes, {BvhQuality::Balanced, 4});
  EXPECT_NEAR(sahCost(serial), sahCost(parallel), 1e-6 * sahCost(serial));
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
