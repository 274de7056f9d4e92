#include "render/scene_buffers.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "shared/constants.h"
#include "vulkan/context.h"

namespace vkm {
namespace {

const std::array<uint32_t, GpuSceneData::kArrayCount> kArrayBindings = GpuSceneData::arrayBindings();

}  // namespace

std::vector<BindingSpec> sceneBindings(const ShaderPlan& features) {
  uint32_t imageTextures = features.imageTextures;
  std::vector<BindingSpec> b = {{VKM_BINDING_HEADER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER}};
  for (uint32_t binding : kArrayBindings) b.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER});
  b.push_back({VKM_BINDING_MESH_INSTANCES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER});
  b.push_back({VKM_BINDING_MESH_TLAS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER});
  if (features.meshes && features.meshRayQuery)
    b.push_back({VKM_BINDING_MESH_AS, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR});
  if (features.meshes && features.meshTexels) {
    b.push_back({VKM_BINDING_MESH_NODE_TEXELS, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER});
    b.push_back({VKM_BINDING_MESH_TRIANGLE_TEXELS, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER});
  }
  if (imageTextures) b.push_back({VKM_BINDING_TEXTURES, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, imageTextures});
  return b;
}

std::vector<BindingSpec> renderBindings(const ShaderPlan& features) {
  std::vector<BindingSpec> b = sceneBindings(features);
  bool bound = features.outputsBound();
  auto storage = [&](uint32_t binding) { b.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}); };
  if (bound) storage(VKM_BINDING_OUTPUT);
  storage(VKM_BINDING_COUNTERS);
  if (features.multiView) storage(VKM_BINDING_VIEWS);
  if (bound && features.countsSdfSteps()) storage(VKM_BINDING_SDF_STATS);
  if (bound && features.refineList) storage(VKM_BINDING_REFINE_LIST);
  if (bound && features.aovs) storage(VKM_BINDING_AOVS);
  return b;
}

std::vector<uint32_t> sceneSpecialization(const SceneDesc& scene, const PlacedScene& placed, FrameSetup frame,
                                          const ShaderPlan& features) {
  std::vector<uint32_t> spec(VKM_SPEC_COUNT, 0);
  // Run-time counts (the über shader) and run-time knobs (the default) leave theirs 0, so every
  // value shares one pipeline.
  if (!features.runtimeCounts) {
    for (size_t k = 0; k < placed.kindCounts.size(); ++k) spec[VKM_SPEC_FIRST_KIND + k] = placed.kindCounts[k];
    spec[VKM_SPEC_LIGHT_COUNT] = static_cast<uint32_t>(scene.lights.size());
  }
  spec[VKM_SPEC_SDF_COUNT] = static_cast<uint32_t>(scene.sdfObjects.size());
  if (features.constantKnobs) {
    spec[VKM_SPEC_SAMPLES] = frame.samplesPerPixel;
    spec[VKM_SPEC_MAX_DEPTH] = scene.quality.maxDepth;
    spec[VKM_SPEC_SDF_MAX_STEPS] = scene.quality.sdfMaxSteps;
  }
  return spec;
}

SceneBuffers::SceneBuffers(const Context& ctx, const SceneDesc& scene, const PlacedScene& placed,
                           const ShaderPlan& features, FrameSetup frame, UploadPath meshUploads) {
  Precision precision = features.precision;
  textures_ = std::make_unique<TextureSet>(ctx, scene);
  if (textures_->count() && !ctx.info().nonUniformSampledImages)
    fail(ErrorKind::Device, scene.file + ": image textures need shaderSampledImageArrayNonUniformIndexing, which " +
                                ctx.info().name + " lacks");
  if (!scene.meshInstances.empty()) {
    meshes_ =
        std::make_unique<MeshBuffers>(ctx, scene, precision, features.meshRayQuery, features.meshTexels, meshUploads);
  } else {
    noInstances_ = Buffer(ctx, 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload, "no mesh instances");
    noTlas_ = Buffer(ctx, 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload, "no mesh TLAS");
  }
  GpuSceneData data = packScene(scene, placed, precision, frame, meshes_ ? meshes_->addresses() : MeshAddresses{});
  uploaded_ = data;
  header_ = Buffer(ctx, data.header.size(), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload, "scene header");
  header_.write(data.header.data(), data.header.size());
  const auto sources = data.arrays();
  for (size_t i = 0; i < arrays_.size(); ++i) {
    const Bytes& bytes = *sources[i];
    // Empty arrays still need a buffer to bind.
    arrays_[i] = Buffer(ctx, std::max<size_t>(bytes.size(), 64), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload,
                        "scene array " + std::to_string(kArrayBindings[i]));
    if (!bytes.empty()) arrays_[i].write(bytes.data(), bytes.size());
  }
}

SceneBuffers::~SceneBuffers() = default;

size_t SceneBuffers::update(const SceneDesc& scene, const PlacedScene& placed, Precision precision, FrameSetup frame) {
  GpuSceneData data = packScene(scene, placed, precision, frame, meshes_ ? meshes_->addresses() : MeshAddresses{});
  size_t bytes = 0;
  if (data.header != uploaded_.header) {
    header_.write(data.header.data(), data.header.size());
    bytes += data.header.size();
  }
  const auto next = data.arrays(), last = uploaded_.arrays();
  for (size_t i = 0; i < arrays_.size(); ++i) {
    if (*next[i] == *last[i]) continue;
    if (next[i]->size() != last[i]->size())
      fail(ErrorKind::Internal, "SceneBuffers::update: the scene changed shape; build new buffers instead");
    arrays_[i].write(next[i]->data(), next[i]->size());
    bytes += next[i]->size();
  }
  uploaded_ = std::move(data);
  return bytes;
}

void SceneBuffers::bind(const ComputeProgram& program) const {
  program.bindBuffer(VKM_BINDING_HEADER, header_.handle(), VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
  for (size_t i = 0; i < arrays_.size(); ++i)
    program.bindBuffer(kArrayBindings[i], arrays_[i].handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  textures_->bind(program);
  if (meshes_) {
    meshes_->bind(program);
  } else {
    program.bindBuffer(VKM_BINDING_MESH_INSTANCES, noInstances_.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    program.bindBuffer(VKM_BINDING_MESH_TLAS, noTlas_.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  }
}

}  // namespace vkm
