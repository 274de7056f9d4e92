#include "mesh/bvh.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <future>
#include <thread>

#include "core/error.h"
#include "core/threads.h"
#include "core/timer.h"

namespace vkm {
namespace {

constexpr uint32_t kMaxBins = 32;

struct Settings {
  uint32_t bins;
  uint32_t maxLeaf;
  float traversalCost;  // a node visit, in triangle tests
};

Settings settingsFor(BvhQuality q) {
  switch (q) {
    case BvhQuality::Fast: return {8, 8, 1.0f};
    case BvhQuality::High: return {32, 4, 1.0f};
    default: return {16, 8, 1.0f};
  }
}

class Builder {
 public:
  Builder(std::span<const Aabb> bounds, Settings settings, uint32_t threads)
      : bounds_(bounds), settings_(settings), nodes_(std::max<size_t>(1, 2 * bounds.size())) {
    centroids_.resize(bounds.size());
    for (size_t i = 0; i < bounds.size(); ++i) centroids_[i] = 0.5f * (bounds[i].min + bounds[i].max);
    primitives_.resize(bounds.size());
    for (uint32_t i = 0; i < primitives_.size(); ++i) primitives_[i] = i;
    uint32_t levels = 0;
    while ((1u << levels) < threads) ++levels;
    spawnDepth_ = threads > 1 ? levels + 2 : 0;  // a few tasks per thread keep both cores busy
  }

  Bvh build() {
    next_ = 1;
    uint32_t depth = buildNode(0, 0, static_cast<uint32_t>(primitives_.size()), 1);
    Bvh bvh;
    nodes_.resize(next_);
    bvh.nodes = std::move(nodes_);
    bvh.primitives = std::move(primitives_);
    bvh.maxLeafSize = settings_.maxLeaf;
    bvh.depth = depth;
    return bvh;
  }

 private:
  struct Bin {
    Aabb bounds;
    uint32_t count = 0;
  };

  // Builds node `index` over primitives_[begin, end); returns the subtree's depth.
  uint32_t buildNode(uint32_t index, uint32_t begin, uint32_t end, uint32_t depth) {
    BvhNode& node = nodes_[index];
    Aabb centroidBounds;
    node.bounds = Aabb{};
    for (uint32_t i = begin; i < end; ++i) {
      node.bounds.grow(bounds_[primitives_[i]]);
      centroidBounds.grow(centroids_[primitives_[i]]);
    }
    uint32_t count = end - begin;
    auto makeLeaf = [&] {
      node.first = begin;
      node.count = count;
      return depth;
    };
    if (count == 1) return makeLeaf();

    // The best split over every axis by SAH, in units of the node's area.
    float bestCost = std::numeric_limits<float>::max();
    int bestAxis = -1;
    uint32_t bestSplit = 0;
    const uint32_t bins = settings_.bins;
    for (int axis = 0; axis < 3; ++axis) {
      float lo = centroidBounds.min[axis], extent = centroidBounds.max[axis] - lo;
      if (!(extent > 0)) continue;
      std::array<Bin, kMaxBins> bin{};
      float scale = float(bins) / extent;
      for (uint32_t i = begin; i < end; ++i) {
        uint32_t p = primitives_[i];
        uint32_t b = std::min(bins - 1, static_cast<uint32_t>((centroids_[p][axis] - lo) * scale));
        bin[b].bounds.grow(bounds_[p]);
        ++bin[b].count;
      }
      std::array<float, kMaxBins> rightCost{};
      Aabb right;
      uint32_t rightCount = 0;
      for (uint32_t b = bins - 1; b > 0; --b) {
        right.grow(bin[b].bounds);
        rightCount += bin[b].count;
        rightCost[b] = right.area() * float(rightCount);
      }
      Aabb left;
      uint32_t leftCount = 0;
      for (uint32_t b = 0; b + 1 < bins; ++b) {
        left.grow(bin[b].bounds);
        leftCount += bin[b].count;
        float cost = left.area() * float(leftCount) + rightCost[b + 1];
        if (leftCount > 0 && leftCount < count && cost < bestCost) {
          bestCost = cost;
          bestAxis = axis;
          bestSplit = b + 1;
        }
      }
    }
    float area = node.bounds.area();
    float splitCost = settings_.traversalCost + (area > 0 ? bestCost / area : float(count));
    if (bestAxis < 0) {
      if (count <= settings_.maxLeaf) return makeLeaf();
    } else if (count <= settings_.maxLeaf && float(count) <= splitCost) {
      return makeLeaf();
    }

    uint32_t middle;
    if (bestAxis >= 0) {
      float lo = centroidBounds.min[bestAxis];
      float scale = float(bins) / (centroidBounds.max[bestAxis] - lo);
      uint32_t* split = std::partition(&primitives_[begin], &primitives_[begin] + count, [&](uint32_t p) {
        return std::min(bins - 1, static_cast<uint32_t>((centroids_[p][bestAxis] - lo) * scale)) < bestSplit;
      });
      middle = static_cast<uint32_t>(split - primitives_.data());
    } else {
      middle = begin + count / 2;  // every centroid in one place: split by count
    }
    uint32_t left = next_.fetch_add(2);
    node.first = left;
    node.count = 0;
    if (depth <= spawnDepth_ && count > 16384) {
      auto task = std::async(std::launch::async, [=, this] { return buildNode(left, begin, middle, depth + 1); });
      uint32_t rightDepth = buildNode(left + 1, middle, end, depth + 1);
      return std::max(task.get(), rightDepth);
    }
    return std::max(buildNode(left, begin, middle, depth + 1), buildNode(left + 1, middle, end, depth + 1));
  }

  std::span<const Aabb> bounds_;
  Settings settings_;
  std::vector<glm::vec3> centroids_;
  std::vector<uint32_t> primitives_;
  std::vector<BvhNode> nodes_;
  std::atomic<uint32_t> next_{1};
  uint32_t spawnDepth_ = 0;
};

}  // namespace

Bvh buildBvh(std::span<const Aabb> bounds, const BvhBuildOptions& options) {
  if (bounds.empty()) fail(ErrorKind::Internal, "buildBvh: nothing to build over");
  Stopwatch watch;
  uint32_t threads = options.threads ? options.threads : threadCount();
  Settings settings = settingsFor(options.quality);
  if (options.maxLeafSize) settings.maxLeaf = std::min(options.maxLeafSize, kBvhMaxLeafSize);
  Builder builder(bounds, settings, threads);
  Bvh bvh = builder.build();
  bvh.buildMs = watch.ms();
  return bvh;
}

double sahCost(const Bvh& bvh) {
  double rootArea = double(bvh.nodes[0].bounds.area()), cost = 0;
  if (!(rootArea > 0)) return double(bvh.primitives.size());
  for (const BvhNode& n : bvh.nodes) cost += double(n.bounds.area()) / rootArea * (n.leaf() ? double(n.count) : 1.0);
  return cost;
}

}  // namespace vkm
