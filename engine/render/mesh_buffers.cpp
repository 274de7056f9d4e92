#include "render/mesh_buffers.h"

#include <algorithm>

#include "core/error.h"
#include "gpu/layout.h"
#include "mesh/triangle_mesh.h"
#include "render/ray_query_scene.h"
#include "shared/constants.h"
#include "vulkan/context.h"

namespace vkm {
namespace {

Buffer upload(const Context& ctx, const Bytes& bytes, VkBufferUsageFlags usage, const char* name) {
  Buffer b(ctx, std::max<size_t>(bytes.size(), 64), usage, MemoryUse::Upload, name);
  if (!bytes.empty()) b.write(bytes.data(), bytes.size());
  return b;
}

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
                         bool texels) {
  PackedMeshes meshes = packMeshes(scene, rayQuery);
  PackedInstances instances = packInstances(scene, meshes, precision);
  stats_.triangles = meshes.triangleCount;
  stats_.instances = scene.meshInstances.size();
  stats_.nodes = meshes.nodeCount;
  stats_.buildMs = meshes.buildMs;
  stats_.depth = meshes.maxDepth;
  if (meshes.maxDepth > VKM_BVH_STACK_SIZE || instances.depth > VKM_BVH_STACK_SIZE)
    fail(ErrorKind::Input, scene.file + ": a mesh BVH is " + std::to_string(std::max(meshes.maxDepth, instances.depth)) +
                               " levels deep, more than the traversal stack's " + std::to_string(VKM_BVH_STACK_SIZE));
  if (!scene.meshes.empty() && !ctx.info().bufferDeviceAddress)
    fail(ErrorKind::Device, scene.file + ": meshes need bufferDeviceAddress, which " + ctx.info().name + " lacks");

  VkBufferUsageFlags addressed = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
  VkBufferUsageFlags buildInput = rayQuery ? VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR : 0;
  VkBufferUsageFlags texelUse = texels ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT : 0;
  nodes_ = upload(ctx, meshes.nodes, addressed | texelUse, "mesh BVH nodes");
  triangles_ = upload(ctx, meshes.triangles, addressed | texelUse, "mesh triangles");
  if (texels) {
    nodeTexels_ = BufferView(ctx, nodes_, VK_FORMAT_R32G32B32A32_SFLOAT, 0, VK_WHOLE_SIZE, "mesh BVH node texels");
    triangleTexels_ =
        BufferView(ctx, triangles_, VK_FORMAT_R32G32B32A32_SFLOAT, 0, VK_WHOLE_SIZE, "mesh triangle texels");
  }
  infos_ = upload(ctx, meshes.infos, addressed, "mesh triangle infos");
  vertices_ = upload(ctx, meshes.vertices, addressed | buildInput, "mesh vertices");
  if (rayQuery) indices_ = upload(ctx, meshes.indices, addressed | buildInput, "mesh indices");
  instances_ = upload(ctx, instances.instances, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "mesh instances");
  tlas_ = upload(ctx, instances.tlasNodes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "mesh top-level BVH");
  addresses_ = {nodes_.deviceAddress(), triangles_.deviceAddress(), infos_.deviceAddress(), vertices_.deviceAddress()};
  for (const Buffer* b : {&nodes_, &triangles_, &infos_, &vertices_, &indices_, &instances_, &tlas_})
    stats_.gpuBytes += b->size();
  if (rayQuery && !scene.meshInstances.empty()) {
    rayQuery_ = std::make_unique<RayQueryScene>(ctx, scene, meshes, vertices_, indices_);
    stats_.accelBuildMs = rayQuery_->buildMs();
    stats_.gpuBytes += rayQuery_->bytes();
  }
  layout_ = std::move(meshes);
  for (Bytes* b : {&layout_.nodes, &layout_.triangles, &layout_.infos, &layout_.vertices, &layout_.indices})
    Bytes().swap(*b);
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
