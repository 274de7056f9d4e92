#include "mesh/bvh.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "core/error.h"
#include "core/threads.h"
#include "core/timer.h"
#include "mesh/bvh_build_detail.h"

namespace vkm {
namespace bvh_detail {

// A block's nodes are its subtree in the order the serial build writes them (a node's pair, then
// its left subtree, then its right), which is the order this walk gives them: the walk renumbers
// the nodes outside blocks, leaves each block a run of its size and copies the blocks in parallel,
// their child indices moved with them.
LargeArray<BvhNode> NodeStore::take() const {
  std::vector<UsedBlock> blocks = blocks_;
  std::sort(blocks.begin(), blocks.end(), [](const UsedBlock& a, const UsedBlock& b) { return a.first < b.first; });
  size_t total = next_.load();
  for (const UsedBlock& b : blocks) total -= b.end - b.used;
  LargeArray<BvhNode> out(total);
  struct Copy {
    uint32_t from, count, to;
  };
  std::vector<Copy> copies;
  out[0] = nodes_[0];
  uint32_t next = 1;
  std::vector<uint32_t> stack{0};
  while (!stack.empty()) {
    uint32_t at = stack.back();
    stack.pop_back();
    if (out[at].leaf()) continue;
    uint32_t old = out[at].first;
    auto b = std::lower_bound(blocks.begin(), blocks.end(), old,
                              [](const UsedBlock& u, uint32_t slot) { return u.first < slot; });
    out[at].first = next;
    if (b != blocks.end() && b->first == old) {  // the node that reserved the block: its subtree is the block
      copies.push_back({old, b->used - old, next});
      next += b->used - old;
      continue;
    }
    out[next] = nodes_[old];
    out[next + 1] = nodes_[old + 1];
    stack.push_back(next + 1);
    stack.push_back(next);
    next += 2;
  }
  if (next != total)
    fail(ErrorKind::Internal, "BVH build: the packed tree has " + std::to_string(next) + " of " +
                                  std::to_string(total) + " nodes");
  tbb::parallel_for(size_t(0), copies.size(), [&](size_t c) {
    const Copy& copy = copies[c];
    for (uint32_t k = 0; k < copy.count; ++k) {
      BvhNode n = nodes_[copy.from + k];
      if (!n.leaf()) n.first = n.first - copy.from + copy.to;
      out[copy.to + k] = n;
    }
  });
  return out;
}

RangeBounds makeRefs(std::span<const Aabb> bounds, bool parallel, PrimRefs& refs) {
  refs.resize(bounds.size());
  auto fill = [&](const tbb::blocked_range<size_t>& r, RangeBounds acc) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      f4 lo = f4of(bounds[i].min);
      lo[3] = std::bit_cast<float>(static_cast<uint32_t>(i));
      refs[i] = {lo, f4of(bounds[i].max)};
      acc.grow(refs[i]);
    }
    return acc;
  };
  if (!parallel) return fill(tbb::blocked_range<size_t>(0, bounds.size()), RangeBounds{});
  return tbb::parallel_reduce(tbb::blocked_range<size_t>(0, bounds.size(), 16384), RangeBounds{}, fill,
                              [](RangeBounds a, const RangeBounds& b) { a.grow(b); return a; });
}

}  // namespace bvh_detail

namespace {

struct Settings {
  bool morton;  // Morton order (LBVH) rather than binned SAH
  bvh_detail::SahOptions sah;  // the Morton build uses only its maxLeaf
};

Settings settingsFor(BvhQuality q) {
  switch (q) {
    case BvhQuality::Fast: return {true, {0, 0, 8}};
    case BvhQuality::High: return {false, {32, 2, 4}};
    default: return {false, {16, 20, 8}};
  }
}

Bvh build(std::span<const Aabb> bounds, const Settings& settings, bool parallel) {
  using namespace bvh_detail;
  PrimRefs refs;
  RangeBounds all = makeRefs(bounds, parallel, refs);
  Bvh bvh;
  if (settings.morton) buildMorton(refs, all, settings.sah.maxLeaf, parallel, bvh);
  else buildSah(refs, all, settings.sah, parallel, bvh);
  LargeArray<uint32_t> primitives(refs.size());
  auto ids = [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) primitives[i] = refs[i].id();
  };
  if (parallel) tbb::parallel_for(tbb::blocked_range<size_t>(0, refs.size(), 65536), ids);
  else ids(tbb::blocked_range<size_t>(0, refs.size()));
  bvh.primitives = std::move(primitives);
  bvh.maxLeafSize = settings.sah.maxLeaf;
  return bvh;
}

}  // namespace

Bvh buildBvh(std::span<const Aabb> bounds, const BvhBuildOptions& options) {
  if (bounds.empty()) fail(ErrorKind::Internal, "buildBvh: nothing to build over");
  Stopwatch watch;
  uint32_t threads = options.threads ? options.threads : threadCount();
  Settings settings = settingsFor(options.quality);
  if (options.maxLeafSize) settings.sah.maxLeaf = std::min(options.maxLeafSize, kBvhMaxLeafSize);
  Bvh bvh;
  // No more than the machine runs at once (TBB warns on a bigger arena and ignores the rest).
  threads = std::min<uint32_t>(threads, static_cast<uint32_t>(tbb::info::default_concurrency()));
  if (threads > 1 && !options.threads) {
    inHostThreads([&] { bvh = build(bounds, settings, true); });  // --threads bounds the build
  } else if (threads > 1) {
    tbb::task_arena arena(static_cast<int>(threads));  // a count of the caller's own
    arena.execute([&] { bvh = build(bounds, settings, true); });
  } else {
    bvh = build(bounds, settings, false);
  }
  bvh.buildMs = watch.ms();
  return bvh;
}

std::vector<Aabb> triangleBoxes(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles) {
  std::vector<Aabb> boxes(triangles.size());
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) boxes[t].grow(positions[triangles[t][k]]);
  return boxes;
}

double sahCost(const Bvh& bvh) {
  double rootArea = double(bvh.nodes[0].bounds.area()), cost = 0;
  if (!(rootArea > 0)) return double(bvh.primitives.size());
  for (const BvhNode& n : bvh.nodes) cost += double(n.bounds.area()) / rootArea * (n.leaf() ? double(n.count) : 1.0);
  return cost;
}

}  // namespace vkm
