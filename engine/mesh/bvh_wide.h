#pragma once
// A 4-wide BVH collapsed from a binary one (Wald et al. 2008, "Getting rid of packets"): each
// wide node takes a binary node's children and, while it has fewer than four, opens the child
// with the largest surface area. Leaves stay the binary tree's. The GPU node quantises its
// children's boxes to 8 bits an axis (gpu/wide_node.h), so a wide node is 64 bytes like a binary
// one and one fetch tests four boxes: half the node visits and stack operations a ray makes.
#include <array>
#include <cstdint>
#include <vector>

#include "core/large_array.h"
#include "mesh/bvh.h"

namespace vkm {

inline constexpr uint32_t kWideBvhArity = 4;
inline constexpr uint32_t kWideLeafChild = 0xffffffffu;  // WideBvhNode::wide of a leaf child

struct WideBvhNode {
  uint32_t count = 0;  // children, 2..4; 1 only for a root that is a leaf
  std::array<uint32_t, kWideBvhArity> binary{};  // each child's node in Bvh::nodes (box, leaf range)
  std::array<uint32_t, kWideBvhArity> wide{};    // an interior child's index in WideBvh::nodes, else kWideLeafChild
};

struct WideBvh {
  LargeArray<WideBvhNode> nodes;  // nodes[0] is the root; siblings' nodes are adjacent
  uint32_t depth = 0;              // wide levels on the longest path
  // The most entries a traversal's stack can hold: a visit pushes every hit interior child but
  // the one it enters, so along a path the pushes add up (bounded against VKM_BVH_STACK_SIZE).
  uint32_t maxStack = 0;
};

WideBvh collapseToWide(const Bvh& binary);

}  // namespace vkm
