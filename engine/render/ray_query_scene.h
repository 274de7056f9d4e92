#pragma once
// The ray-query mesh backend's data: driver-built acceleration structures (VK_KHR_acceleration_structure),
// one bottom level per mesh over the same vertex and index buffers the project's BVH path uses,
// and a top level over the instances (custom index = the instance's id). The shader traverses them
// with GL_EXT_ray_query; on GPUs that is hardware traversal.
#include <vulkan/vulkan.h>

#include <vector>

#include "gpu/mesh_packing.h"
#include "vulkan/compute_program.h"
#include "vulkan/resources.h"

namespace vkm {

class Context;

class RayQueryScene {
 public:
  RayQueryScene(const Context& ctx, const SceneDesc& scene, const MeshLayout& meshes, const Buffer& vertices,
                const Buffer& indices);
  ~RayQueryScene();
  RayQueryScene(const RayQueryScene&) = delete;
  RayQueryScene& operator=(const RayQueryScene&) = delete;

  void bind(const ComputeProgram& program) const;
  double buildMs() const { return buildMs_; }
  uint64_t bytes() const;

 private:
  struct Structure {
    VkAccelerationStructureKHR handle = VK_NULL_HANDLE;
    Buffer storage;
  };
  Structure create(VkAccelerationStructureTypeKHR type, VkDeviceSize size, const char* name);
  struct LevelBuilds;
  void prepare(LevelBuilds& level, size_t i, VkAccelerationStructureTypeKHR type, uint32_t primitives, const char* name,
               Structure& into);
  LevelBuilds bottomLevels(const SceneDesc& scene, const MeshLayout& meshes, const Buffer& vertices,
                           const Buffer& indices);
  LevelBuilds topLevel(const SceneDesc& scene);
  void buildAll(const SceneDesc& scene, const MeshLayout& meshes, const Buffer& vertices, const Buffer& indices,
                VkDeviceSize scratchAlign);
  void release();

  const Context& ctx_;
  PFN_vkCreateAccelerationStructureKHR create_ = nullptr;
  PFN_vkDestroyAccelerationStructureKHR destroy_ = nullptr;
  PFN_vkGetAccelerationStructureBuildSizesKHR sizes_ = nullptr;
  PFN_vkCmdBuildAccelerationStructuresKHR build_ = nullptr;
  PFN_vkGetAccelerationStructureDeviceAddressKHR address_ = nullptr;
  std::vector<Structure> bottom_;
  Structure top_;
  Buffer instances_;
  double buildMs_ = 0;
};

}  // namespace vkm
