#pragma once
// Bounding volume hierarchies over boxes (triangles of a mesh, or instances of meshes), built on
// the CPU: binned SAH (mesh/bvh_sah_build.cpp) or Morton order (mesh/bvh_morton_build.cpp) over
// 32-byte primitive references sorted in place, in parallel with TBB (`threads`); the tree does
// not depend on the thread count.
#include <glm/glm.hpp>

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/held_array.h"

namespace vkm {

struct Aabb {
  glm::vec3 min{std::numeric_limits<float>::max()};
  glm::vec3 max{-std::numeric_limits<float>::max()};
  void grow(glm::vec3 p) { min = glm::min(min, p); max = glm::max(max, p); }
  void grow(const Aabb& b) { min = glm::min(min, b.min); max = glm::max(max, b.max); }
  bool empty() const { return min.x > max.x; }
  float area() const {
    if (empty()) return 0;
    glm::vec3 d = max - min;
    return 2 * (d.x * d.y + d.y * d.z + d.z * d.x);
  }
  bool contains(const Aabb& b) const {
    return glm::all(glm::lessThanEqual(min, b.min)) && glm::all(glm::greaterThanEqual(max, b.max));
  }
};

// Build quality. Fast: Morton order (LBVH), no SAH, leaves up to 8; Balanced: binned SAH, 16
// bins, leaves up to 8; High: 32 bins, leaves up to 4 (slower builds, cheaper trees).
enum class BvhQuality { Fast, Balanced, High };

struct BvhBuildOptions {
  BvhQuality quality = BvhQuality::Balanced;
  uint32_t threads = 0;  // 0: the machine's cores
  uint32_t maxLeafSize = 0;  // 0: the quality's; 1 puts every primitive in a leaf of its own
};

struct BvhNode {
  Aabb bounds;
  uint32_t first = 0;  // leaf: first entry of Bvh::primitives; interior: left child (right = left + 1)
  uint32_t count = 0;  // leaf: primitives (> 0); interior: 0
  bool leaf() const { return count > 0; }
};

// Built, or read in place from the disk cache (mesh/bvh_cache.h).
struct Bvh {
  HeldArray<BvhNode> nodes;        // nodes[0] is the root
  HeldArray<uint32_t> primitives;  // primitive ids in leaf order
  uint32_t maxLeafSize = 0;
  uint32_t depth = 0;
  double buildMs = 0;
};

inline constexpr uint32_t kBvhMaxLeafSize = 16;  // what the GPU node format can address

Bvh buildBvh(std::span<const Aabb> bounds, const BvhBuildOptions& options = {});

// Each triangle's box (indices not checked: tests and benchmarks over generated meshes).
std::vector<Aabb> triangleBoxes(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles);

// The SAH cost of a built tree (traversal 1, intersection 1 per primitive), for comparing qualities.
double sahCost(const Bvh& bvh);

}  // namespace vkm
