// Morton-order BVH (Lauterbach et al. 2009, "LBVH"): the centroids' 30-bit Morton codes, sorted
// by a radix sort, and every node split where its codes first differ (the highest differing
// bit, found by binary search), leaves of up to maxLeaf primitives. No surface area heuristic:
// a build a few times faster than binned SAH for a tree that traces slower (the `fast` quality).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

#include "mesh/bvh_build_detail.h"

namespace vkm::bvh_detail {
namespace {

constexpr uint32_t kParallelSubtree = 4 * 1024;

// 10 bits of x spread to every third bit.
uint32_t spreadBits(uint32_t x) {
  x = (x | (x << 16)) & 0x030000FFu;
  x = (x | (x << 8)) & 0x0300F00Fu;
  x = (x | (x << 4)) & 0x030C30C3u;
  x = (x | (x << 2)) & 0x09249249u;
  return x;
}

// Sorts 64-bit keys by their upper 32 bits (the Morton code; the lower hold the reference's
// index), least significant byte first.
void radixSortByHighWord(std::vector<uint64_t>& keys) {
  std::vector<uint64_t> scratch(keys.size());
  for (int shift = 32; shift < 64; shift += 8) {
    size_t offsets[257] = {};
    for (uint64_t k : keys) ++offsets[((k >> shift) & 0xFF) + 1];
    for (int b = 0; b < 256; ++b) offsets[b + 1] += offsets[b];
    for (uint64_t k : keys) scratch[offsets[(k >> shift) & 0xFF]++] = k;
    keys.swap(scratch);
  }
}

class MortonBuilder {
 public:
  MortonBuilder(PrimRefs& refs, std::vector<uint32_t> codes, uint32_t maxLeaf, bool parallel)
      : refs_(refs), codes_(std::move(codes)), maxLeaf_(maxLeaf), parallel_(parallel),
        nodes_(refs.size(), kParallelSubtree) {}

  void build(Bvh& bvh) {
    Box4 ignored;
    bvh.depth = buildNode(0, 0, static_cast<uint32_t>(refs_.size()), 1, ignored, nullptr);
    bvh.nodes = nodes_.take();
  }

 private:
  // Builds node `index` over [begin, end), puts its box in `box`, returns the subtree's depth.
  uint32_t buildNode(uint32_t index, uint32_t begin, uint32_t end, uint32_t depth, Box4& box, NodeStore::Block* block) {
    BvhNode& node = nodes_[index];
    const uint32_t count = end - begin;
    if (count <= maxLeaf_) {
      Box4 leafBox = Box4::empty();
      for (uint32_t i = begin; i < end; ++i) leafBox.grow(refs_[i].lo, refs_[i].hi);
      node.bounds = leafBox.aabb();
      node.first = begin;
      node.count = count;
      box = leafBox;
      return depth;
    }
    uint32_t first = codes_[begin], last = codes_[end - 1], middle;
    if (first == last) {
      middle = begin + count / 2;  // one code for all: split by count
    } else {
      // The first code with the highest differing bit set.
      uint32_t bit = 31u - static_cast<uint32_t>(std::countl_zero(first ^ last));
      uint32_t prefix = last >> bit;
      middle = static_cast<uint32_t>(
          std::lower_bound(codes_.begin() + begin, codes_.begin() + end, prefix,
                           [bit](uint32_t code, uint32_t p) { return (code >> bit) < p; }) -
          codes_.begin());
    }
    Box4 leftBox, rightBox;  // each written by its subtree
    uint32_t leftDepth = 0, rightDepth = 0;
    buildChildren(
        nodes_, node, count, parallel_, kParallelSubtree, block,
        [&](uint32_t at, NodeStore::Block* b) { leftDepth = buildNode(at, begin, middle, depth + 1, leftBox, b); },
        [&](uint32_t at, NodeStore::Block* b) { rightDepth = buildNode(at, middle, end, depth + 1, rightBox, b); });
    box = leftBox;
    box.grow(rightBox);
    node.bounds = box.aabb();
    return std::max(leftDepth, rightDepth);
  }

  PrimRefs& refs_;
  std::vector<uint32_t> codes_;
  uint32_t maxLeaf_;
  bool parallel_;
  NodeStore nodes_;
};

}  // namespace

void buildMorton(PrimRefs& refs, const RangeBounds& bounds, uint32_t maxLeaf, bool parallel, Bvh& bvh) {
  const size_t n = refs.size();
  // Codes of the centroids in the centroids' box, 10 bits an axis.
  f4 lo = bounds.centroids.lo, extent = bounds.centroids.hi - lo, scale;
  for (int a = 0; a < 4; ++a) scale[a] = a < 3 && extent[a] > 0 ? 1023.0f / extent[a] : 0.0f;
  std::vector<uint64_t> keys(n);
  auto encode = [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      i4 q = __builtin_convertvector(vmin(vmax((refs[i].centroid2() - lo) * scale, splat(0)), splat(1023)), i4);
      uint32_t code = (spreadBits(uint32_t(q[0])) << 2) | (spreadBits(uint32_t(q[1])) << 1) | spreadBits(uint32_t(q[2]));
      keys[i] = (uint64_t(code) << 32) | i;
    }
  };
  if (parallel) tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 16384), encode);
  else encode(tbb::blocked_range<size_t>(0, n));
  radixSortByHighWord(keys);
  PrimRefs sorted(n);
  std::vector<uint32_t> codes(n);
  auto gather = [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      sorted[i] = refs[uint32_t(keys[i])];
      codes[i] = uint32_t(keys[i] >> 32);
    }
  };
  if (parallel) tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 16384), gather);
  else gather(tbb::blocked_range<size_t>(0, n));
  refs.swap(sorted);
  MortonBuilder(refs, std::move(codes), maxLeaf, parallel).build(bvh);
}

}  // namespace vkm::bvh_detail
