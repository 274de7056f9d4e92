// Binned SAH (Wald 2007): every node bins its centroids on all three axes in one pass, keeps the
// cheapest split plane by the surface area heuristic (or becomes a leaf when that is cheaper),
// and partitions its references in place. Big nodes bin in parallel chunks; big subtrees build
// as TBB tasks.
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <atomic>

#include "mesh/bvh_build_detail.h"

namespace vkm::bvh_detail {
namespace {

constexpr uint32_t kMaxBins = 32;
constexpr float kTraversalCost = 1.0f;  // a node visit, in triangle tests
// Nodes at least this big bin their primitives in parallel chunks; subtrees at least
// kParallelSubtree big are built as tasks of their own.
constexpr uint32_t kParallelBinning = 64 * 1024;
constexpr uint32_t kParallelSubtree = 4 * 1024;
constexpr uint32_t kTwoBinSets = 64;  // nodes at least this big bin into two sets

// Maps (doubled) centroids to bins on all three axes at once.
struct BinMapping {
  f4 lo, scale, last;
  uint32_t count;
  BinMapping(const Box4& centroids, uint32_t bins) : lo(centroids.lo), last(splat(float(bins - 1))), count(bins) {
    f4 extent = centroids.hi - centroids.lo;
    for (int a = 0; a < 3; ++a) scale[a] = extent[a] > 0 ? float(bins) / extent[a] : 0.0f;
    scale[3] = 0;
  }
  i4 bins(const PrimRef& p) const {
    return __builtin_convertvector(vmin(vmax((p.centroid2() - lo) * scale, splat(0)), last), i4);
  }
};

// The bins of all three axes over one node, filled in one pass over its primitives: a box of
// 32 bytes and a count each, in arrays apart. Only the first `bins` of each axis are used, and
// only they are cleared: a node of a few primitives should not pay for clearing 32.
struct BinSet {
  std::array<std::array<Box4, kMaxBins>, 3> box;  // [axis][bin]
  std::array<i4, kMaxBins> count;                  // [bin], a lane an axis

  explicit BinSet(uint32_t bins) {
    for (uint32_t b = 0; b < bins; ++b) box[0][b] = box[1][b] = box[2][b] = Box4::empty(), count[b] = i4{};
  }

  void add(const PrimRef& p, const BinMapping& map) {
    i4 b = map.bins(p);
    for (int a = 0; a < 3; ++a) {
      box[a][b[a]].grow(p.lo, p.hi);
      ++count[b[a]][a];
    }
  }
  void merge(const BinSet& o, uint32_t bins) {
    for (uint32_t b = 0; b < bins; ++b) {
      for (int a = 0; a < 3; ++a) box[a][b].grow(o.box[a][b]);
      count[b] += o.count[b];
    }
  }
};

class SahBuilder {
 public:
  SahBuilder(PrimRefs& refs, const SahOptions& options, bool parallel)
      : bins_(std::min(options.bins, kMaxBins)), primitivesPerBin_(std::max(options.primitivesPerBin, 1u)),
        maxLeaf_(options.maxLeaf), parallel_(parallel), refs_(refs.data()), refCount_(refs.size()),
        nodes_(refs.size(), kParallelSubtree) {}

  void build(const RangeBounds& bounds, Bvh& bvh) {
    bvh.depth = buildNode(0, 0, static_cast<uint32_t>(refCount_), bounds, 1, nullptr);
    bvh.nodes = nodes_.take();
  }

 private:
  struct Split {
    int axis = -1;
    uint32_t bin = 0;  // primitives in bins below it go left
    float cost = std::numeric_limits<float>::max();
    Box4 leftBox, rightBox;  // the unions of the bins on either side
  };

  void binRange(uint32_t begin, uint32_t end, const BinMapping& map, BinSet& set) const {
    if (end - begin >= kTwoBinSets && (!parallel_ || end - begin < kParallelBinning)) {
      // Even and odd primitives into two sets, merged after: neighbours mostly share a bin, and
      // one set makes each update wait for the one before.
      BinSet odd(map.count);
      uint32_t i = begin;
      for (; i + 1 < end; i += 2) set.add(refs_[i], map), odd.add(refs_[i + 1], map);
      if (i < end) set.add(refs_[i], map);
      set.merge(odd, map.count);
      return;
    }
    if (!parallel_ || end - begin < kParallelBinning) {
      for (uint32_t i = begin; i < end; ++i) set.add(refs_[i], map);
      return;
    }
    binInParallel(begin, end, map, set);
  }

  // Kept out of line so the serial path, which nearly every node takes, stays small.
  [[gnu::noinline]] void binInParallel(uint32_t begin, uint32_t end, const BinMapping& map, BinSet& set) const {
    set = tbb::parallel_reduce(
        tbb::blocked_range<uint32_t>(begin, end, 16384), set,
        [&](const tbb::blocked_range<uint32_t>& r, BinSet part) {
          for (uint32_t i = r.begin(); i < r.end(); ++i) part.add(refs_[i], map);
          return part;
        },
        [&](BinSet a, const BinSet& b) { a.merge(b, map.count); return a; });
  }

  Split bestSplit(uint32_t begin, uint32_t end, const BinMapping& map) const {
    const uint32_t bins = map.count, count = end - begin;
    BinSet set(bins);
    binRange(begin, end, map, set);
    Split best;
    for (int a = 0; a < 3; ++a) {
      if (!(map.scale[a] > 0)) continue;
      const auto& box = set.box[a];
      std::array<float, kMaxBins> rightCost;  // [1, bins) written before read
      Box4 right = Box4::empty();
      uint32_t rightCount = 0;
      for (uint32_t b = bins - 1; b > 0; --b) {
        right.grow(box[b]);
        rightCount += set.count[b][a];
        rightCost[b] = right.area() * float(rightCount);
      }
      Box4 left = Box4::empty();
      uint32_t leftCount = 0;
      for (uint32_t b = 0; b + 1 < bins; ++b) {
        left.grow(box[b]);
        leftCount += set.count[b][a];
        float cost = left.area() * float(leftCount) + rightCost[b + 1];
        if (leftCount > 0 && leftCount < count && cost < best.cost) best.axis = a, best.bin = b + 1, best.cost = cost;
      }
    }
    if (best.axis >= 0) {
      best.leftBox = best.rightBox = Box4::empty();
      for (uint32_t b = 0; b < bins; ++b) (b < best.bin ? best.leftBox : best.rightBox).grow(set.box[best.axis][b]);
    }
    return best;
  }

  // Moves the primitives of `split`'s left side to the front of [begin, end) and returns where
  // the right side starts, with both sides' bounds (their boxes are the split's, from the bins;
  // the pass gathers their centroids' boxes).
  uint32_t partition(uint32_t begin, uint32_t end, const BinMapping& map, const Split& split, RangeBounds& left,
                     RangeBounds& right) {
    // Only the split's axis: the same arithmetic as map.bins() on that lane, so the same bin.
    const int axis = split.axis;
    const float lo = map.lo[axis], scale = map.scale[axis], last = map.last[axis];
    auto isLeft = [&, axis, lo, scale, last](const PrimRef& p) {
      float c = p.lo[axis] + p.hi[axis];  // lanes 0-2 of centroid2()
      return uint32_t(std::min(std::max((c - lo) * scale, 0.0f), last)) < split.bin;
    };
    // The centroids' boxes in locals, which stay in registers (through `left` and `right` each
    // update was a load and a store).
    Box4 leftCentroids = Box4::empty(), rightCentroids = Box4::empty();
    auto grow = [](Box4& centroids, const PrimRef& p) {
      f4 c = p.centroid2();
      centroids.grow(c, c);
    };
    uint32_t i = begin, j = end;
    for (;;) {
      while (i < j && isLeft(refs_[i])) grow(leftCentroids, refs_[i++]);
      while (i < j && !isLeft(refs_[j - 1])) grow(rightCentroids, refs_[--j]);
      if (i >= j) break;
      std::swap(refs_[i], refs_[j - 1]);
      grow(leftCentroids, refs_[i++]);
      grow(rightCentroids, refs_[--j]);
    }
    left = {split.leftBox, leftCentroids};
    right = {split.rightBox, rightCentroids};
    return i;
  }

  // Builds node `index` over refs_[begin, end), whose bounds are `bounds`; returns the
  // subtree's depth.
  uint32_t buildNode(uint32_t index, uint32_t begin, uint32_t end, const RangeBounds& bounds, uint32_t depth,
                     NodeStore::Block* block) {
    BvhNode& node = nodes_[index];
    node.bounds = bounds.box.aabb();
    const uint32_t count = end - begin;
    auto makeLeaf = [&] {
      node.first = begin;
      node.count = count;
      return depth;
    };
    // Two primitives are a leaf without binning them (Embree's minimum leaf size): splitting
    // them hardly ever pays, and the saved binning was 15 % of the build (the SAH cost of
    // bench_mesh.json's tree unchanged, 63.3).
    if (count <= std::min(2u, maxLeaf_)) return makeLeaf();

    // Bins by the node's size: 4 and one a primitivesPerBin primitives, at most the quality's. A
    // small node's extra bins stay mostly empty, and clearing and sweeping them was most of its
    // cost. Balanced takes Embree's binner's rule, 4 + count / 20: it built the 1M-triangle knot
    // 9 % faster than count / 2 bins (at least 4) did, for an SAH cost 0.5 % higher (63.7 against
    // 63.4). High keeps more, 4 + count / 2.
    BinMapping map(bounds.centroids, std::min(bins_, 4u + count / primitivesPerBin_));
    Split split = bestSplit(begin, end, map);
    float area = node.bounds.area();
    float splitCost = kTraversalCost + (area > 0 ? split.cost / area : float(count));
    if (split.axis < 0) {
      if (count <= maxLeaf_) return makeLeaf();
    } else if (count <= maxLeaf_ && float(count) <= splitCost) {
      return makeLeaf();
    }

    RangeBounds leftBounds, rightBounds;
    uint32_t middle = 0;
    if (split.axis >= 0) middle = partition(begin, end, map, split, leftBounds, rightBounds);
    if (split.axis < 0 || middle == begin || middle == end) {  // every centroid in one place: split by count
      middle = begin + count / 2;
      leftBounds = rightBounds = RangeBounds{};
      for (uint32_t i = begin; i < middle; ++i) leftBounds.grow(refs_[i]);
      for (uint32_t i = middle; i < end; ++i) rightBounds.grow(refs_[i]);
    }
    uint32_t leftDepth = 0, rightDepth = 0;
    buildChildren(
        nodes_, node, count, parallel_, kParallelSubtree, block,
        [&](uint32_t at, NodeStore::Block* b) { leftDepth = buildNode(at, begin, middle, leftBounds, depth + 1, b); },
        [&](uint32_t at, NodeStore::Block* b) { rightDepth = buildNode(at, middle, end, rightBounds, depth + 1, b); });
    return std::max(leftDepth, rightDepth);
  }

  uint32_t bins_, primitivesPerBin_, maxLeaf_;
  bool parallel_;
  PrimRef* refs_;  // a plain pointer: through the vector, every access reloaded its data pointer
  size_t refCount_;
  NodeStore nodes_;
};

}  // namespace

void buildSah(PrimRefs& refs, const RangeBounds& bounds, const SahOptions& options, bool parallel, Bvh& bvh) {
  SahBuilder(refs, options, parallel).build(bounds, bvh);
}

}  // namespace vkm::bvh_detail
