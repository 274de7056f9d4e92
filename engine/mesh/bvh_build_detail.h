#pragma once
// What the BVH builders share (private to engine/mesh): four-float SIMD vectors through the
// compilers' vector extension (GCC and Clang, any target), boxes of them, and the 32-byte
// primitive references both builders sort in place.
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <memory>
#include <mutex>
#include <utility>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/error.h"
#include "core/large_array.h"
#include "mesh/bvh.h"

namespace vkm::bvh_detail {

// Four floats in one SIMD register through the compilers' vector extension (GCC and Clang, any
// target): the builder's inner loops are a few vector instructions a primitive.
typedef float f4 __attribute__((vector_size(16)));
typedef int32_t i4 __attribute__((vector_size(16)));

inline f4 vmin(f4 a, f4 b) { return a < b ? a : b; }
inline f4 vmax(f4 a, f4 b) { return a > b ? a : b; }
inline f4 splat(float x) { return f4{x, x, x, x}; }
inline f4 f4of(glm::vec3 v) { return f4{v.x, v.y, v.z, 0}; }
inline glm::vec3 vec3of(f4 v) { return {v[0], v[1], v[2]}; }

// A box of vectors (lane 3 unused); empty when inverted. Trivial, so arrays of bins are not
// initialised before the builder clears the few it uses: start one from empty().
struct Box4 {
  f4 lo, hi;
  static Box4 empty() { return {splat(std::numeric_limits<float>::max()), splat(-std::numeric_limits<float>::max())}; }
  void grow(f4 l, f4 h) { lo = vmin(lo, l), hi = vmax(hi, h); }
  void grow(const Box4& b) { grow(b.lo, b.hi); }
  Aabb aabb() const { return {vec3of(lo), vec3of(hi)}; }
  float area() const {
    if (lo[0] > hi[0]) return 0;
    f4 d = hi - lo;
    return 2 * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0]);
  }
};

// A primitive as the builder moves it: its box, with its id in the low corner's fourth lane, in
// 32 bytes sorted in place as nodes split (Embree's PrimRef), so every pass over a node reads
// one contiguous range.
struct PrimRef {
  f4 lo, hi;  // hi[3] is 0
  uint32_t id() const { return std::bit_cast<uint32_t>(lo[3]); }
  // Twice the centroid (lane 3: 0; the id's bits are masked off before any arithmetic).
  f4 centroid2() const { return std::bit_cast<f4>(std::bit_cast<i4>(lo) & i4{-1, -1, -1, 0}) + hi; }
};
static_assert(sizeof(PrimRef) == 32);

// References written whole before they are read: no clearing of 32 MB for a million (and no
// faulting its pages in on one thread).
using PrimRefs = LargeArray<PrimRef>;

// A range's box and its centroids' box (centroids doubled, as PrimRef gives them).
struct RangeBounds {
  Box4 box = Box4::empty(), centroids = Box4::empty();
  void grow(const PrimRef& p) {
    box.grow(p.lo, p.hi);
    f4 c = p.centroid2();
    centroids.grow(c, c);
  }
  void grow(const RangeBounds& o) {
    box.grow(o.box);
    centroids.grow(o.centroids);
  }
};

// The nodes a build writes, taken from the allocator uninitialised (BvhNode is an aggregate, so
// the storage holds its objects implicitly): only the pages the build reaches are faulted in.
// Children come in pairs. A subtree one thread builds alone takes a block of its own first
// (room for the most it can need: two slots a primitive), so threads never contend for the
// shared counter nor write into each other's cache lines; take() packs the tree without the
// blocks' unused slots. Its blocks use about a quarter of their slots, so it must never be on huge
// pages (they would clear all of them: 64 MB for a million primitives).
class NodeStore {
 public:
  // A subtree's slots: the next free one and the end.
  struct Block {
    uint32_t next = 0, end = 0;
  };
  // Nodes with at least `parallelSubtree` primitives may take pairs from the shared counter.
  NodeStore(size_t primitives, uint32_t parallelSubtree)
      : capacity_(2 * primitives + 4 * (primitives / std::max(1u, parallelSubtree) + 1)),
        nodes_(std::allocator<BvhNode>().allocate(capacity_)) {}
  ~NodeStore() { std::allocator<BvhNode>().deallocate(nodes_, capacity_); }
  NodeStore(const NodeStore&) = delete;
  NodeStore& operator=(const NodeStore&) = delete;

  BvhNode& operator[](uint32_t i) { return nodes_[i]; }
  Block reserve(uint32_t primitives) {
    uint32_t first = next_.fetch_add(2 * primitives, std::memory_order_relaxed);
    return {first, first + 2 * primitives};
  }
  // A pair of children: from `block` where there is one, else from the shared counter.
  uint32_t allocatePair(Block* block) {
    if (!block) return next_.fetch_add(2, std::memory_order_relaxed);
    if (block->next + 2 > block->end) fail(ErrorKind::Internal, "BVH build: a subtree outgrew its block");
    uint32_t first = block->next;
    block->next += 2;
    return first;
  }
  // Called by the node that reserved `block` (at slot `first`) once its subtree is built.
  void finished(uint32_t first, const Block& block) {
    std::lock_guard<std::mutex> lock(mutex_);
    blocks_.push_back({first, block.next, block.end});
  }
  // The tree from the root (slot 0) with its pairs renumbered densely, depth first: the serial
  // build's layout, whatever the threads did (mesh/bvh.cpp).
  LargeArray<BvhNode> take() const;

 private:
  size_t capacity_;
  BvhNode* nodes_;
  std::atomic<uint32_t> next_{1};
  struct UsedBlock {
    uint32_t first, used, end;  // [first, used) holds the subtree's nodes, [used, end) is unused
  };
  std::mutex mutex_;
  std::vector<UsedBlock> blocks_;
};

// Makes `node` (over `count` primitives) interior: takes its pair of children (from the subtree's
// block, which the first node below the parallel levels reserves) and builds them,
// buildLeft(index, block) and buildRight(index, block), as two TBB tasks when the node has
// `parallelSubtree` primitives or more.
template <typename BuildLeft, typename BuildRight>
void buildChildren(NodeStore& nodes, BvhNode& node, uint32_t count, bool parallel, uint32_t parallelSubtree,
                   NodeStore::Block* block, BuildLeft&& buildLeft, BuildRight&& buildRight) {
  NodeStore::Block own;
  if (parallel && !block && count < parallelSubtree) {
    own = nodes.reserve(count);
    block = &own;
  }
  const uint32_t reserved = block == &own ? own.next : 0;
  uint32_t left = nodes.allocatePair(block);
  node.first = left;
  node.count = 0;
  auto leftTask = [&] { buildLeft(left, block); };
  auto rightTask = [&] { buildRight(left + 1, block); };
  if (parallel && count >= parallelSubtree) {
    tbb::parallel_invoke(leftTask, rightTask);
  } else {
    leftTask();
    rightTask();
  }
  if (block == &own) nodes.finished(reserved, own);
}

// The primitives' references (in input order) and their bounds, filled in parallel chunks when
// `parallel`.
RangeBounds makeRefs(std::span<const Aabb> bounds, bool parallel, PrimRefs& refs);

// Builds over `refs` (sorted in place) into `bvh` (nodes, primitives, depth) by binned SAH, or by
// Morton order (LBVH): split where the centroids' Morton codes first differ.
struct SahOptions {
  uint32_t bins;              // a big node's, on each axis (at most 32)
  uint32_t primitivesPerBin;  // a smaller node's: 4 and one a this many primitives
  uint32_t maxLeaf;
};
void buildSah(PrimRefs& refs, const RangeBounds& bounds, const SahOptions& options, bool parallel, Bvh& bvh);
void buildMorton(PrimRefs& refs, const RangeBounds& bounds, uint32_t maxLeaf, bool parallel, Bvh& bvh);

}  // namespace vkm::bvh_detail
