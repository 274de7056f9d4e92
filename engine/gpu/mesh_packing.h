#pragma once
// Meshes in the shared layout: a bottom-level BVH per mesh (binned SAH), its triangles in leaf
// order, their vertex attributes, and the top level over the scene's instances. The bottom
// levels are float data in either precision; instances carry their transform in the build's.
#include <cstdint>
#include <vector>

#include "gpu/gpu_scene.h"
#include "mesh/bvh.h"

namespace vkm {

struct PackedMeshes {
  Bytes nodes, triangles, infos, vertices;  // BvhNode[], MeshTriangle[], MeshTriangleInfo[], MeshVertex[]
  Bytes indices;                            // uint32 x 3 per triangle, for driver-built structures (withIndices)
  std::vector<uint32_t> roots;              // per mesh: its root in `nodes`
  std::vector<uint32_t> firstVertex, firstTriangle;  // per mesh, into vertices / infos
  std::vector<Aabb> bounds;                 // per mesh, object space
  uint64_t triangleCount = 0, nodeCount = 0;
  uint32_t maxDepth = 0;
  double buildMs = 0;                       // every bottom-level BVH
};

// `withIndices`: also the index array driver-built structures read (the ray-query backend).
PackedMeshes packMeshes(const SceneDesc& scene, bool withIndices = false);

struct PackedInstances {
  Bytes instances;  // MeshInstance[] in scene order
  Bytes tlasNodes;  // BvhNode[]
  uint32_t depth = 0;
};

PackedInstances packInstances(const SceneDesc& scene, const PackedMeshes& meshes, Precision precision);

// The object-to-world box of a box.
Aabb transformBounds(const Aabb& box, const glm::dmat4& worldFromObject);

}  // namespace vkm
