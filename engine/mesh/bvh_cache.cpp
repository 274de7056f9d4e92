#include "mesh/bvh_cache.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/threads.h"
#include "core/timer.h"

namespace vkm {
namespace {

// Bumped whenever the builders' trees change (bins, leaf rules, split order), so entries of an
// older builder are not taken for this one's (they would still render correctly: they are
// checked, but they are not the tree this build makes).
constexpr uint32_t kBuilderVersion = 1;

static_assert(sizeof(BvhNode) == 32, "BvhNode is stored raw");

// The tree read in place from its entry, which the tree then keeps mapped.
bool unpack(std::shared_ptr<const CacheEntry> entry, Bvh& bvh) {
  const std::span<const std::byte> bytes = *entry;
  uint64_t header[4];
  if (bytes.size() < sizeof header) return false;
  std::memcpy(header, bytes.data(), sizeof header);
  const uint64_t nodes = header[2], prims = header[3];
  if (header[0] > kBvhMaxLeafSize || nodes > bytes.size() / sizeof(BvhNode) || prims > bytes.size() / sizeof(uint32_t) ||
      bytes.size() != sizeof header + nodes * sizeof(BvhNode) + prims * sizeof(uint32_t))
    return false;
  bvh.maxLeafSize = static_cast<uint32_t>(header[0]);
  bvh.depth = static_cast<uint32_t>(header[1]);
  // The payload starts 64-byte aligned (CacheEntry), so the nodes and ids are aligned in it.
  const auto* nodeBytes = bytes.data() + sizeof header;
  const auto* nodesFirst = reinterpret_cast<const BvhNode*>(nodeBytes);
  const auto* primsFirst = reinterpret_cast<const uint32_t*>(nodeBytes + nodes * sizeof(BvhNode));
  bvh.nodes = HeldArray<BvhNode>(std::span(nodesFirst, nodes), entry);
  bvh.primitives = HeldArray<uint32_t>(std::span(primsFirst, prims), entry);
  return true;
}

}  // namespace

std::vector<std::byte> packBvh(const Bvh& bvh) {
  const uint64_t header[4] = {bvh.maxLeafSize, bvh.depth, bvh.nodes.size(), bvh.primitives.size()};
  const size_t nodeBytes = bvh.nodes.size() * sizeof(BvhNode), primBytes = bvh.primitives.size() * sizeof(uint32_t);
  std::vector<std::byte> out(sizeof header + nodeBytes + primBytes);
  std::memcpy(out.data(), header, sizeof header);
  std::memcpy(out.data() + sizeof header, bvh.nodes.data(), nodeBytes);
  std::memcpy(out.data() + sizeof header + nodeBytes, bvh.primitives.data(), primBytes);
  return out;
}

std::string bvhCacheKey(std::span<const Aabb> bounds, const BvhBuildOptions& options) {
  const std::string_view boxes(reinterpret_cast<const char*>(bounds.data()), bounds.size_bytes());
  return "builder " + std::to_string(kBuilderVersion) + " quality " + std::to_string(int(options.quality)) +
         " max-leaf " + std::to_string(options.maxLeafSize) + " boxes " + std::to_string(bounds.size()) + " " +
         fingerprintHex(boxes);
}

bool bvhFitsBounds(const Bvh& bvh, std::span<const Aabb> bounds) {
  const size_t n = bvh.nodes.size(), p = bounds.size();
  if (n == 0 || bvh.primitives.size() != p || bvh.maxLeafSize > kBvhMaxLeafSize) return false;
  // Each primitive once in the leaf order.
  std::vector<bool> seen(p, false);
  for (uint32_t id : bvh.primitives) {
    if (id >= p || seen[id]) return false;
    seen[id] = true;
  }
  // From the root: children after their parent (so no node is reached twice, nor a cycle), inside
  // its box; leaves' ranges in order, covering every primitive, each primitive inside its leaf;
  // the depth the traversal's stack is sized by, as stored.
  struct Visit {
    uint32_t node, depth;
  };
  std::vector<Visit> stack{{0, 1}};
  std::vector<uint32_t> leaves;
  uint64_t covered = 0;
  uint32_t depth = 0;
  while (!stack.empty()) {
    const Visit at = stack.back();
    stack.pop_back();
    const BvhNode& node = bvh.nodes[at.node];
    depth = std::max(depth, at.depth);
    if (node.leaf()) {
      if (node.count > bvh.maxLeafSize || node.first != covered || uint64_t(node.first) + node.count > p) return false;
      leaves.push_back(at.node);
      covered += node.count;
      continue;
    }
    if (node.first <= at.node || uint64_t(node.first) + 1 >= n) return false;
    if (!node.bounds.contains(bvh.nodes[node.first].bounds) || !node.bounds.contains(bvh.nodes[node.first + 1].bounds))
      return false;
    stack.push_back({node.first + 1, at.depth + 1});
    stack.push_back({node.first, at.depth + 1});
  }
  if (covered != p || depth != bvh.depth) return false;
  // Each primitive inside its leaf's box, leaves in parallel (the boxes are read in leaf order,
  // scattered: most of the check's time).
  std::atomic<bool> inside{true};
  inHostThreads([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 16384), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t l = r.begin(); l < r.end(); ++l) {
        const BvhNode& leaf = bvh.nodes[leaves[l]];
        for (uint32_t k = leaf.first; k < leaf.first + leaf.count; ++k)
          if (!leaf.bounds.contains(bounds[bvh.primitives[k]])) inside.store(false, std::memory_order_relaxed);
      }
    });
  });
  return inside.load();
}

Bvh buildBvhCached(std::span<const Aabb> bounds, const BvhBuildOptions& options, const DiskCache& cache,
                   bool& loaded) {
  loaded = false;
  if (!cache.enabled() || bounds.size() < kBvhCacheMinPrimitives) return buildBvh(bounds, options);
  Stopwatch watch;
  const std::string key = bvhCacheKey(bounds, options);
  if (auto entry = cache.load("bvh", key)) {
    Bvh bvh;
    if (unpack(std::make_shared<const CacheEntry>(std::move(*entry)), bvh) && bvhFitsBounds(bvh, bounds)) {
      bvh.buildMs = watch.ms();
      loaded = true;
      return bvh;
    }
  }
  Bvh bvh = buildBvh(bounds, options);
  cache.store("bvh", key, packBvh(bvh));
  return bvh;
}

}  // namespace vkm
