#include "render/mesh_buffers.h"

#include <algorithm>

#include "core/error.h"
#include "core/timer.h"
#include "gpu/layout.h"
#include "mesh/triangle_mesh.h"
#include "render/ray_query_scene.h"
#include "shared/constants.h"
#include "vulkan/context.h"

namespace vkm {
namespace {

// Texels per node and per triangle (RGBA32F, 16 bytes each).
constexpr uint64_t kNodeTexels = sizeof(gpu::LayoutF::BvhNode) / 16;
constexpr uint64_t kTriangleTexels = sizeof(gpu::LayoutF::MeshTriangle) / 16;

}  // namespace

bool useMeshTexels(MeshFetch fetch, const SceneDesc& scene, const DeviceInfo& device) {
  if (fetch == MeshFetch::Addresses || scene.meshInstances.empty()) return false;
  // A BVH over n triangles has at most n nodes (each holds both children's boxes), and each
  // triangle sits in one leaf: an upper bound known before the build.
  uint64_t triangles = 0;
  for (const MeshDesc& m : scene.meshes) triangles += m.mesh->triangleCount();
  uint64_t texels = std::max(triangles * kNodeTexels, triangles * kTriangleTexels);
  bool fits = texels <= device.maxTexelBufferElements;
  if (fetch == MeshFetch::Texels && !fits)
    fail(ErrorKind::Device, scene.file + ": fetching its meshes as texels needs up to " + std::to_string(texels) +
                                " texels per buffer, more than " + device.name + "'s maxTexelBufferElements (" +
                                std::to_string(device.maxTexelBufferElements) + "); fetch them by address instead");
  return fits;
}

MeshBuffers::MeshBuffers(const Context& ctx, const SceneDesc& scene, Precision precision, bool rayQuery,
                         bool texels, UploadPath path) {
  MeshBvhs built = buildMeshBvhs(scene);
  const MeshLayout& layout = built.layout;
  PackedInstances instances = packInstances(scene, layout, precision);
  stats_.triangles = layout.triangleCount;
  stats_.instances = scene.meshInstances.size();
  stats_.nodes = layout.nodeCount;
  stats_.buildMs = layout.buildMs;
  stats_.cachedBvhs = layout.cachedBvhs;
  stats_.depth = layout.maxDepth;
  if (layout.maxStack > VKM_BVH_STACK_SIZE || instances.depth > VKM_BVH_STACK_SIZE)
    fail(ErrorKind::Input, scene.file + ": walking a mesh BVH can need " +
                               std::to_string(std::max(layout.maxStack, instances.depth)) +
                               " stack entries, more than the traversal stack's " + std::to_string(VKM_BVH_STACK_SIZE) +
                               (layout.wide ? " (a binary BVH, quality.bvh_width 2, needs fewer)" : ""));
  if (!scene.meshes.empty() && !ctx.info().bufferDeviceAddress)
    fail(ErrorKind::Device, scene.file + ": meshes need bufferDeviceAddress, which " + ctx.info().name + " lacks");

  // The arrays are written once, by writeMeshArrays, straight into the memory the device reads
  // (or its staging buffers on a discrete GPU).
  Stopwatch watch;
  VkBufferUsageFlags addressed = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
  VkBufferUsageFlags buildInput = rayQuery ? VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR : 0;
  VkBufferUsageFlags texelUse = texels ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT : 0;
  UploadBatch batch(ctx, path);
  MeshArrays arrays;
  arrays.nodes = batch.add(nodes_, layout.nodeBytes(), addressed | texelUse, "mesh BVH nodes");
  arrays.triangles = batch.add(triangles_, layout.triangleBytes(), addressed | texelUse, "mesh triangles");
  arrays.infos = batch.add(infos_, layout.infoBytes(), addressed, "mesh triangle infos");
  arrays.vertices = batch.add(vertices_, layout.vertexBytes(), addressed | buildInput, "mesh vertices");
  if (rayQuery) arrays.indices = batch.add(indices_, layout.indexBytes(), addressed | buildInput, "mesh indices");
  writeMeshArrays(scene, built, arrays);
  // The instances stay host-visible: updateInstances rewrites them in place as they move.
  auto hostVisible = [&](const Bytes& bytes, const char* name) {
    Buffer b(ctx, std::max<size_t>(bytes.size(), 64), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload, name);
    if (!bytes.empty()) b.write(bytes.data(), bytes.size());
    return b;
  };
  instances_ = hostVisible(instances.instances, "mesh instances");
  tlas_ = hostVisible(instances.tlasNodes, "mesh top-level BVH");
  batch.finish();
  stats_.writeMs = watch.ms();
  if (texels) {
    nodeTexels_ = BufferView(ctx, nodes_, VK_FORMAT_R32G32B32A32_SFLOAT, 0, VK_WHOLE_SIZE, "mesh BVH node texels");
    triangleTexels_ =
        BufferView(ctx, triangles_, VK_FORMAT_R32G32B32A32_SFLOAT, 0, VK_WHOLE_SIZE, "mesh triangle texels");
  }
  addresses_ = {nodes_.deviceAddress(), triangles_.deviceAddress(), infos_.deviceAddress(), vertices_.deviceAddress()};
  for (const Buffer* b : {&nodes_, &triangles_, &infos_, &vertices_, &indices_, &instances_, &tlas_})
    stats_.gpuBytes += b->size();
  if (rayQuery && !scene.meshInstances.empty()) {
    rayQuery_ = std::make_unique<RayQueryScene>(ctx, scene, layout, vertices_, indices_);
    stats_.accelBuildMs = rayQuery_->buildMs();
    stats_.gpuBytes += rayQuery_->bytes();
  }
  layout_ = std::move(built.layout);
}

MeshBuffers::~MeshBuffers() = default;

bool MeshBuffers::updateInstances(const SceneDesc& scene, Precision precision) {
  if (rayQuery_) return false;
  PackedInstances packed = packInstances(scene, layout_, precision);
  if (packed.instances.size() > instances_.size() || packed.tlasNodes.size() > tlas_.size() ||
      packed.depth > VKM_BVH_STACK_SIZE)
    return false;
  instances_.write(packed.instances.data(), packed.instances.size());
  tlas_.write(packed.tlasNodes.data(), packed.tlasNodes.size());
  return true;
}

void MeshBuffers::bind(const ComputeProgram& program) const {
  program.bindBuffer(VKM_BINDING_MESH_INSTANCES, instances_.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  program.bindBuffer(VKM_BINDING_MESH_TLAS, tlas_.handle(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  if (rayQuery_) rayQuery_->bind(program);
  if (nodeTexels_.handle()) {
    program.bindTexelBuffer(VKM_BINDING_MESH_NODE_TEXELS, nodeTexels_.handle(), VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER);
    program.bindTexelBuffer(VKM_BINDING_MESH_TRIANGLE_TEXELS, triangleTexels_.handle(),
                            VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER);
  }
}

}  // namespace vkm
