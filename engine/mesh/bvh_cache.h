#pragma once
// Built BVHs kept in the disk cache (kind "bvh"), so a big mesh's tree is built once per machine,
// not once per process: a render farm's frames, a batch's jobs and every warm start of a mesh
// scene load it instead (bench_mesh.json: 215 ms of SAH build for 1M triangles). The key is the
// primitives' boxes (their XXH3), the build options and the builder's version. A loaded tree is
// read in place from its mapped entry (no copy) and checked whole (every node and primitive in
// range and reached once, every box inside its parent's) before it is used, and rebuilt where it
// fails.
#include <span>
#include <string>
#include <vector>

#include "cache/disk_cache.h"
#include "mesh/bvh.h"

namespace vkm {

// Below this many primitives a build is quicker than the lookup (mesh.json's meshes: 2.5 ms).
inline constexpr size_t kBvhCacheMinPrimitives = 65536;

// The BVH over `bounds` that buildBvh(bounds, options) gives, from `cache` where it holds one
// (`loaded` true; buildMs is then the lookup's time), else built and stored.
Bvh buildBvhCached(std::span<const Aabb> bounds, const BvhBuildOptions& options, const DiskCache& cache,
                   bool& loaded);

// The entry's key: the builder's version, the options, the boxes' count and fingerprint.
std::string bvhCacheKey(std::span<const Aabb> bounds, const BvhBuildOptions& options);

// The entry's payload: max leaf size, depth, node and primitive counts (u64 each), the nodes, the
// primitives.
std::vector<std::byte> packBvh(const Bvh& bvh);

// Whether `bvh` is a whole tree over `bounds`: what a loaded entry must be before it is used.
bool bvhFitsBounds(const Bvh& bvh, std::span<const Aabb> bounds);

}  // namespace vkm
