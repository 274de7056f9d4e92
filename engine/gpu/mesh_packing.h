#pragma once
// Meshes in the shared layout: a bottom-level BVH per mesh, its triangles in leaf order, their
// vertex attributes, and the top level over the scene's instances. The bottom levels are float
// data in either precision; instances carry their transform in the build's.
//
// Two steps, so the arrays can be written straight into the memory the device reads: build
// the BVHs (which fixes every array's size), then write the arrays, in parallel, wherever the
// caller points (mapped device memory, a staging buffer, or host vectors: packMeshes).
#include <cstdint>
#include <span>
#include <vector>

#include "gpu/gpu_scene.h"
#include "mesh/bvh.h"
#include "mesh/bvh_wide.h"

namespace vkm {

// Where each mesh sits in the arrays, and their sizes.
struct MeshLayout {
  std::vector<uint32_t> roots;                       // per mesh: its root in the node array
  std::vector<uint32_t> firstVertex, firstTriangle;  // per mesh, into vertices / infos
  std::vector<Aabb> bounds;                          // per mesh, object space
  uint64_t triangleCount = 0, nodeCount = 0, vertexCount = 0;
  bool wide = false;      // 4-wide nodes (BvhWideNode, QualityDesc::bvhWidth 4), else binary (BvhNode)
  uint32_t maxDepth = 0;  // node levels on the longest path
  uint32_t maxStack = 0;  // the most traversal-stack entries a walk can need
  double buildMs = 0;     // every bottom-level BVH, with the wide collapse (or their cache lookups)
  uint32_t cachedBvhs = 0;  // bottom levels loaded from the disk cache (mesh/bvh_cache.h), not built

  size_t nodeBytes() const;      // BvhNode[] or BvhWideNode[] (the same size)
  size_t triangleBytes() const;  // MeshTriangle[], in leaf order
  size_t infoBytes() const;      // MeshTriangleInfo[], in the meshes' order
  size_t vertexBytes() const;    // MeshVertex[]
  size_t indexBytes() const;     // uint32 x 3 a triangle, for driver-built structures
};

// The bottom levels, built.
struct MeshBvhs {
  MeshLayout layout;
  std::vector<Bvh> bvhs;      // per mesh
  std::vector<WideBvh> wide;  // per mesh, collapsed from bvhs where layout.wide
};

// Checks the meshes' indices and builds a BVH per mesh (binned SAH or Morton, scene.quality),
// collapsed to a wide one where scene.quality.bvhWidth is 4.
MeshBvhs buildMeshBvhs(const SceneDesc& scene);

// Destinations of exactly the layout's sizes; `indices` empty where no index array is wanted.
struct MeshArrays {
  std::span<std::byte> nodes, triangles, infos, vertices, indices;
};

// Writes every array, each in parallel chunks (TBB).
void writeMeshArrays(const SceneDesc& scene, const MeshBvhs& built, const MeshArrays& out);

// Both steps into host memory (benchmarks and tests). `withIndices`: also the index array.
struct PackedMeshes : MeshLayout {
  Bytes nodes, triangles, infos, vertices, indices;
};
PackedMeshes packMeshes(const SceneDesc& scene, bool withIndices = false);

struct PackedInstances {
  Bytes instances;  // MeshInstance[] in scene order
  Bytes tlasNodes;  // BvhNode[]
  uint32_t depth = 0;
};

PackedInstances packInstances(const SceneDesc& scene, const MeshLayout& meshes, Precision precision);

// The object-to-world box of a box.
Aabb transformBounds(const Aabb& box, const glm::dmat4& worldFromObject);

}  // namespace vkm
