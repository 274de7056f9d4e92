#include "mesh/bvh_wide.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "core/error.h"
#include "core/threads.h"

namespace vkm {
namespace {

// The binary node's children, then repeatedly the largest-area interior child replaced by its
// two, while there is room (larger children are the likelier to be hit, so opening them saves
// the most visits).
WideBvhNode openChildren(const Bvh& binary, uint32_t node) {
  WideBvhNode w;
  const BvhNode& n = binary.nodes[node];
  if (n.leaf()) {  // only the root of a tiny mesh
    w.count = 1;
    w.binary[0] = node;
    return w;
  }
  w.count = 2;
  w.binary[0] = n.first;
  w.binary[1] = n.first + 1;
  while (w.count < kWideBvhArity) {
    int widest = -1;
    float area = -1;
    for (uint32_t c = 0; c < w.count; ++c) {
      const BvhNode& child = binary.nodes[w.binary[c]];
      if (!child.leaf() && child.bounds.area() > area) area = child.bounds.area(), widest = int(c);
    }
    if (widest < 0) break;
    uint32_t opened = w.binary[widest];
    w.binary[widest] = binary.nodes[opened].first;
    w.binary[w.count++] = binary.nodes[opened].first + 1;
  }
  return w;
}

struct Work {
  uint32_t wide, binary, depth, stack;  // stack: entries held when the walk enters this node
};

// The primitives under binary node `node`. The builders partition their references in place, so
// a subtree's leaves hold one run of Bvh::primitives: from its leftmost leaf's first to its
// rightmost leaf's end. Only the parallel cut goes by it (a tree in another order collapses to
// the same nodes, in less even parts); the walks stop where a child would not come after its
// parent.
uint32_t primitivesUnder(const Bvh& binary, uint32_t node) {
  uint32_t lo = node, hi = node;
  while (!binary.nodes[lo].leaf() && binary.nodes[lo].first > lo) lo = binary.nodes[lo].first;
  while (!binary.nodes[hi].leaf() && binary.nodes[hi].first > hi) hi = binary.nodes[hi].first + 1;
  uint32_t begin = binary.nodes[lo].first, end = binary.nodes[hi].first + binary.nodes[hi].count;
  return end > begin ? end - begin : 0;
}

// Collapses the subtree under binary node `root` into `out` (its root at out.nodes[0]), entered
// at `depth` with `stack` entries held. With a `frontier`, a child whose subtree holds fewer than
// `cut` primitives is not collapsed but left to the frontier: its slot is reserved and filled by
// the caller.
void collapseFrom(const Bvh& binary, Work root, WideBvh& out, uint32_t cut = 0, std::vector<Work>* frontier = nullptr) {
  std::vector<Work> work{{0, root.binary, root.depth, root.stack}};
  out.nodes.emplace_back();
  while (!work.empty()) {
    Work at = work.back();
    work.pop_back();
    WideBvhNode node = openChildren(binary, at.binary);
    uint32_t interior = 0;
    for (uint32_t c = 0; c < node.count; ++c) interior += binary.nodes[node.binary[c]].leaf() ? 0 : 1;
    uint32_t pushed = interior > 0 ? interior - 1 : 0;  // all hit but the one entered
    out.maxStack = std::max(out.maxStack, at.stack + pushed);
    out.depth = std::max(out.depth, at.depth);
    // Interior children take adjacent slots, so one node's children share cache lines.
    for (uint32_t c = 0; c < node.count; ++c) {
      if (binary.nodes[node.binary[c]].leaf()) {
        node.wide[c] = kWideLeafChild;
        continue;
      }
      node.wide[c] = static_cast<uint32_t>(out.nodes.size());
      out.nodes.emplace_back();
      Work child{node.wide[c], node.binary[c], at.depth + 1, at.stack + pushed};
      if (frontier && primitivesUnder(binary, child.binary) < cut) frontier->push_back(child);
      else work.push_back(child);
    }
    out.nodes[at.wide] = node;
  }
}

}  // namespace

// The top of the tree serially, down to subtrees of under 1/256 of the primitives; those in
// parallel, each into nodes of its own, then appended in frontier order. The result does not
// depend on the thread count.
WideBvh collapseToWide(const Bvh& binary) {
  if (binary.nodes.empty()) fail(ErrorKind::Internal, "collapseToWide: an empty BVH");
  WideBvh out;
  constexpr uint32_t kSerialBelow = 65536;
  uint32_t all = primitivesUnder(binary, 0);
  if (all < kSerialBelow) {
    collapseFrom(binary, {0, 0, 1, 0}, out);
    return out;
  }
  std::vector<Work> frontier;
  collapseFrom(binary, {0, 0, 1, 0}, out, std::max<uint32_t>(all / 256, 4096), &frontier);
  std::vector<WideBvh> parts(frontier.size());
  inHostThreads([&] {
    tbb::parallel_for(size_t(0), frontier.size(), [&](size_t i) { collapseFrom(binary, frontier[i], parts[i]); });
  });
  // Part i's root goes to its reserved slot, its other nodes after the top's and earlier parts'.
  std::vector<uint32_t> base(parts.size());
  uint32_t next = static_cast<uint32_t>(out.nodes.size());
  for (size_t i = 0; i < parts.size(); ++i) {
    base[i] = next - 1;  // local index k >= 1 lands at base + k
    next += static_cast<uint32_t>(parts[i].nodes.size() - 1);
    out.depth = std::max(out.depth, parts[i].depth);
    out.maxStack = std::max(out.maxStack, parts[i].maxStack);
  }
  out.nodes.resize(next);
  inHostThreads([&] {
    tbb::parallel_for(size_t(0), parts.size(), [&](size_t i) {
      for (size_t k = 0; k < parts[i].nodes.size(); ++k) {
        WideBvhNode n = parts[i].nodes[k];
        for (uint32_t c = 0; c < n.count; ++c)
          if (n.wide[c] != kWideLeafChild) n.wide[c] += base[i];
        out.nodes[k == 0 ? frontier[i].wide : base[i] + k] = n;
      }
    });
  });
  return out;
}

}  // namespace vkm
