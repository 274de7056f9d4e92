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
  uint32_t bins;
  uint32_t maxLeaf;
};

Settings settingsFor(BvhQuality q) {
  switch (q) {
    case BvhQuality::Fast: return {true, 0, 8};
    case BvhQuality::High: return {false, 32, 4};
    default: return {false, 16, 8};
  }
}

Bvh build(std::span<const Aabb> bounds, const Settings& settings, bool parallel) {
  using namespace bvh_detail;
  PrimRefs refs;
  RangeBounds all = makeRefs(bounds, parallel, refs);
  Bvh bvh;
  if (settings.morton) buildMorton(refs, all, settings.maxLeaf, parallel, bvh);
  else buildSah(refs, all, settings.bins, settings.maxLeaf, parallel, bvh);
  bvh.primitives.resize(refs.size());
  auto ids = [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) bvh.primitives[i] = refs[i].id();
  };
  if (parallel) tbb::parallel_for(tbb::blocked_range<size_t>(0, refs.size(), 65536), ids);
  else ids(tbb::blocked_range<size_t>(0, refs.size()));
  bvh.maxLeafSize = settings.maxLeaf;
  return bvh;
}

}  // namespace

Bvh buildBvh(std::span<const Aabb> bounds, const BvhBuildOptions& options) {
  if (bounds.empty()) fail(ErrorKind::Internal, "buildBvh: nothing to build over");
  Stopwatch watch;
  uint32_t threads = options.threads ? options.threads : threadCount();
  Settings settings = settingsFor(options.quality);
  if (options.maxLeafSize) settings.maxLeaf = std::min(options.maxLeafSize, kBvhMaxLeafSize);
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
