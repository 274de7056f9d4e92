#pragma once
// The scene's GPU buffers (header and arrays, in the shared layout) and the pipeline shape every
// scene pass uses: the bindings, the feature defines and the specialization constants.
#include <array>
#include <vector>

#include <memory>

#include "gpu/gpu_scene.h"
#include "render/mesh_buffers.h"
#include "render/texture_set.h"
#include "vulkan/compute_program.h"
#include "vulkan/resources.h"

namespace vkm {

class Context;

// The bindings of compute/scene/bindings.glsl, shared by the render pass and probe passes.
// Image textures, and the ray-query backend's acceleration structure where the features ask for it.
std::vector<BindingSpec> sceneBindings(const ShaderPlan& features);

// The render pass's bindings (render.comp, render_packets.comp): the scene's, the per-pixel
// outputs where they are bindings rather than device addresses, the counters and the views.
std::vector<BindingSpec> renderBindings(const ShaderPlan& features);

// Specialization constants: per-kind, light and SDF counts; knobs only with ShaderPlan::constantKnobs.
std::vector<uint32_t> sceneSpecialization(const SceneDesc& scene, const PlacedScene& placed, FrameSetup frame,
                                          const ShaderPlan& features);

class SceneBuffers {
 public:
  // features.meshRayQuery: build the driver's acceleration structures for the meshes as well;
  // meshUploads: how the mesh arrays reach device memory.
  SceneBuffers(const Context& ctx, const SceneDesc& scene, const PlacedScene& placed, const ShaderPlan& features,
               FrameSetup frame, UploadPath meshUploads = UploadPath::Auto);
  ~SceneBuffers();
  const MeshStats* meshStats() const { return meshes_ ? &meshes_->stats() : nullptr; }
  void bind(const ComputeProgram& program) const;
  uint32_t imageTextureCount() const { return textures_->count(); }
  // Re-packs a scene of the same shape (same counts and textures) and uploads only the buffers
  // whose bytes changed; returns the bytes uploaded.
  size_t update(const SceneDesc& scene, const PlacedScene& placed, Precision precision, FrameSetup frame);
  // Mesh instances moved (or the scene's origin did): see MeshBuffers::updateInstances.
  bool updateMeshInstances(const SceneDesc& scene, Precision precision) {
    return !meshes_ || meshes_->updateInstances(scene, precision);
  }

 private:
  Buffer header_;
  std::unique_ptr<TextureSet> textures_;
  std::array<Buffer, GpuSceneData::kArrayCount> arrays_;  // GpuSceneData::arrays(), in that order
  std::unique_ptr<MeshBuffers> meshes_;
  Buffer noInstances_, noTlas_;    // bound where the scene has no meshes
  GpuSceneData uploaded_;          // what the buffers hold
};

}  // namespace vkm
