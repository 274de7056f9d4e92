#pragma once
// The scene's meshes on the device: bottom-level BVHs, triangles and vertex attributes in buffers
// reached by device address (so one mesh may exceed maxStorageBufferRange), and the instances
// with their top-level BVH in ordinary storage buffers.
#include <memory>

#include "gpu/gpu_scene.h"
#include "gpu/mesh_packing.h"
#include "vulkan/compute_program.h"
#include "vulkan/resources.h"

namespace vkm {

class Context;
class RayQueryScene;

struct MeshStats {
  uint64_t triangles = 0, instances = 0, nodes = 0;
  double buildMs = 0;       // bottom-level BVHs (CPU)
  double accelBuildMs = 0;  // driver-built acceleration structures (ray-query backend)
  uint64_t gpuBytes = 0;    // device memory of the mesh buffers
  uint32_t depth = 0;       // deepest bottom-level BVH
};

class MeshBuffers {
 public:
  // rayQuery: also build the driver's acceleration structures (VK_KHR_acceleration_structure).
  MeshBuffers(const Context& ctx, const SceneDesc& scene, Precision precision, bool rayQuery);
  ~MeshBuffers();
  MeshBuffers(const MeshBuffers&) = delete;
  MeshBuffers& operator=(const MeshBuffers&) = delete;

  const MeshAddresses& addresses() const { return addresses_; }
  const MeshStats& stats() const { return stats_; }
  void bind(const ComputeProgram& program) const;

 private:
  MeshAddresses addresses_;
  MeshStats stats_;
  Buffer nodes_, triangles_, infos_, vertices_, indices_, instances_, tlas_;
  std::unique_ptr<RayQueryScene> rayQuery_;
};

}  // namespace vkm
