#pragma once
// The scene's meshes on the device: bottom-level BVHs, triangles and vertex attributes in buffers
// reached by device address (so one mesh may exceed maxStorageBufferRange), BVH nodes and
// triangles also as uniform texel buffers where the traversal reads them so, and the instances
// with their top-level BVH in ordinary storage buffers.
#include <memory>

#include "gpu/gpu_scene.h"
#include "gpu/mesh_packing.h"
#include "render/render_types.h"
#include "vulkan/compute_program.h"
#include "vulkan/resources.h"
#include "vulkan/upload_batch.h"

namespace vkm {

class Context;
class RayQueryScene;
struct DeviceInfo;

// Whether the BVH backend reads nodes and triangles through texel buffers: as `fetch` says, and
// for Auto when the scene's nodes and triangles fit in the device's maxTexelBufferElements (an
// RGBA32F texel each 16 bytes: 4 per node, 3 per triangle). Texels that do not fit throw
// Error(Device).
bool useMeshTexels(MeshFetch fetch, const SceneDesc& scene, const DeviceInfo& device);

struct MeshStats {
  uint64_t triangles = 0, instances = 0, nodes = 0;
  double buildMs = 0;       // bottom-level BVHs (CPU), or their lookups in the disk cache
  uint32_t cachedBvhs = 0;  // bottom levels loaded from the disk cache
  double accelBuildMs = 0;  // driver-built acceleration structures (ray-query backend)
  double writeMs = 0;       // the arrays written into device memory (or staging, and copied)
  uint64_t gpuBytes = 0;    // device memory of the mesh buffers
  uint32_t depth = 0;       // deepest bottom-level BVH
};

class MeshBuffers {
 public:
  // rayQuery: also build the driver's acceleration structures (VK_KHR_acceleration_structure);
  // texels: views of the nodes and triangles for the texel-fetch traversal (VKM_MESH_TEXELS).
  // path: how the arrays reach device memory (UploadBatch).
  MeshBuffers(const Context& ctx, const SceneDesc& scene, Precision precision, bool rayQuery, bool texels,
              UploadPath path = UploadPath::Auto);
  ~MeshBuffers();
  MeshBuffers(const MeshBuffers&) = delete;
  MeshBuffers& operator=(const MeshBuffers&) = delete;

  const MeshAddresses& addresses() const { return addresses_; }
  const MeshStats& stats() const { return stats_; }
  void bind(const ComputeProgram& program) const;

  // Moved instances (the same meshes and materials): the instance records and the top level
  // re-packed in place, the bottom levels kept. False where that cannot be done in place (the
  // driver's acceleration structures, or a top level of another size): build new buffers then.
  bool updateInstances(const SceneDesc& scene, Precision precision);

 private:
  MeshLayout layout_;  // the bottom levels' roots, offsets and bounds (their bytes are on the GPU)
  MeshAddresses addresses_;
  MeshStats stats_;
  Buffer nodes_, triangles_, infos_, vertices_, indices_, instances_, tlas_;
  BufferView nodeTexels_, triangleTexels_;
  std::unique_ptr<RayQueryScene> rayQuery_;
};

}  // namespace vkm
