#include "mesh/bvh_wide.h"

#include <algorithm>

#include "core/error.h"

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

}  // namespace

WideBvh collapseToWide(const Bvh& binary) {
  if (binary.nodes.empty()) fail(ErrorKind::Internal, "collapseToWide: an empty BVH");
  WideBvh out;
  struct Work {
    uint32_t wide, binary, depth, stack;  // stack: entries held when the walk enters this node
  };
  std::vector<Work> work{{0, 0, 1, 0}};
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
      work.push_back({node.wide[c], node.binary[c], at.depth + 1, at.stack + pushed});
    }
    out.nodes[at.wide] = node;
  }
  return out;
}

}  // namespace vkm
