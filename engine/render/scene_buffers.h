#pragma once
// The scene's GPU buffers (header and arrays, in the shared layout) and the pipeline shape every
// scene pass uses: the bindings, the feature defines and the specialization constants.
#include <array>
#include <vector>

#include <memory>

#include "gpu/gpu_scene.h"
#include "render/texture_set.h"
#include "vulkan/compute_program.h"
#include "vulkan/resources.h"

namespace vkm {

class Context;

// The bindings of compute/scene/bindings.glsl, shared by the render pass and probe passes.
std::vector<BindingSpec> sceneBindings(uint32_t imageTextures);

// Specialization constants: per-kind counts, light count, samples per pixel.
std::vector<uint32_t> sceneSpecialization(const SceneDesc& scene, const PlacedScene& placed, FrameSetup frame);

class SceneBuffers {
 public:
  SceneBuffers(const Context& ctx, const SceneDesc& scene, const PlacedScene& placed, Precision precision,
               FrameSetup frame);
  void bind(const ComputeProgram& program) const;
  uint32_t imageTextureCount() const { return textures_->count(); }
  // Re-packs a scene of the same shape (same counts and textures) and uploads only the buffers
  // whose bytes changed; returns the bytes uploaded.
  size_t update(const SceneDesc& scene, const PlacedScene& placed, Precision precision, FrameSetup frame);

 private:
  Buffer header_;
  std::unique_ptr<TextureSet> textures_;
  std::array<Buffer, 11> arrays_;  // primitives .. lights, SDF objects
  GpuSceneData uploaded_;          // what the buffers hold
};

}  // namespace vkm
