#include "render/ray_query_scene.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "core/timer.h"
#include "mesh/triangle_mesh.h"
#include "shared/constants.h"
#include "vulkan/check.h"
#include "vulkan/context.h"

namespace vkm {
namespace {

template <typename F>
F load(VkDevice device, const char* name) {
  auto f = reinterpret_cast<F>(vkGetDeviceProcAddr(device, name));
  if (!f) fail(ErrorKind::Device, std::string("the device lacks ") + name + " (VK_KHR_acceleration_structure)");
  return f;
}

VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

}  // namespace

RayQueryScene::RayQueryScene(const Context& ctx, const SceneDesc& scene, const MeshLayout& meshes,
                             const Buffer& vertices, const Buffer& indices)
    : ctx_(ctx) {
  VkDevice device = ctx.device();
  create_ = load<PFN_vkCreateAccelerationStructureKHR>(device, "vkCreateAccelerationStructureKHR");
  destroy_ = load<PFN_vkDestroyAccelerationStructureKHR>(device, "vkDestroyAccelerationStructureKHR");
  sizes_ = load<PFN_vkGetAccelerationStructureBuildSizesKHR>(device, "vkGetAccelerationStructureBuildSizesKHR");
  build_ = load<PFN_vkCmdBuildAccelerationStructuresKHR>(device, "vkCmdBuildAccelerationStructuresKHR");
  address_ = load<PFN_vkGetAccelerationStructureDeviceAddressKHR>(device, "vkGetAccelerationStructureDeviceAddressKHR");

  VkPhysicalDeviceAccelerationStructurePropertiesKHR props{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  props2.pNext = &props;
  vkGetPhysicalDeviceProperties2(ctx.physicalDevice(), &props2);
  VkDeviceSize scratchAlign = std::max<VkDeviceSize>(props.minAccelerationStructureScratchOffsetAlignment, 16);

  try {
    buildAll(scene, meshes, vertices, indices, scratchAlign);
  } catch (...) {
    release();
    throw;
  }
}

// One level's builds: their geometries (which the build infos point into), infos, ranges and
// scratch sizes.
struct RayQueryScene::LevelBuilds {
  std::vector<VkAccelerationStructureGeometryKHR> geometries;
  std::vector<VkAccelerationStructureBuildGeometryInfoKHR> builds;
  std::vector<VkAccelerationStructureBuildRangeInfoKHR> ranges;
  std::vector<VkDeviceSize> scratch;
  explicit LevelBuilds(size_t n) : geometries(n), builds(n), ranges(n), scratch(n) {}
};

// Sizes build `i` of `level` (its geometry and primitive count set), creates its structure and
// points the build at it.
void RayQueryScene::prepare(LevelBuilds& level, size_t i, VkAccelerationStructureTypeKHR type, uint32_t primitives,
                            const char* name, Structure& into) {
  VkAccelerationStructureBuildGeometryInfoKHR& b = level.builds[i];
  b = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR};
  b.type = type;
  b.flags = VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR;
  b.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
  b.geometryCount = 1;
  b.pGeometries = &level.geometries[i];
  VkAccelerationStructureBuildSizesInfoKHR size{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR};
  sizes_(ctx_.device(), VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &b, &primitives, &size);
  into = create(type, size.accelerationStructureSize, name);
  b.dstAccelerationStructure = into.handle;
  level.scratch[i] = size.buildScratchSize;
  level.ranges[i] = {primitives, 0, 0, 0};
}

// Bottom levels: one geometry per mesh, over its slices of the shared vertex and index buffers.
RayQueryScene::LevelBuilds RayQueryScene::bottomLevels(const SceneDesc& scene, const MeshLayout& meshes,
                                                       const Buffer& vertices, const Buffer& indices) {
  size_t meshCount = scene.meshes.size();
  LevelBuilds level(meshCount);
  bottom_.resize(meshCount);
  for (size_t m = 0; m < meshCount; ++m) {
    const TriangleMesh& mesh = *scene.meshes[m].mesh;
    VkAccelerationStructureGeometryKHR& g = level.geometries[m];
    g = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
    g.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
    g.flags = VK_GEOMETRY_OPAQUE_BIT_KHR;
    VkAccelerationStructureGeometryTrianglesDataKHR& t = g.geometry.triangles;
    t = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR};
    t.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
    t.vertexData.deviceAddress = vertices.deviceAddress() + VkDeviceSize(meshes.firstVertex[m]) * 32;
    t.vertexStride = 32;  // MeshVertex: position first
    t.maxVertex = static_cast<uint32_t>(mesh.positions.size() - 1);
    t.indexType = VK_INDEX_TYPE_UINT32;
    t.indexData.deviceAddress = indices.deviceAddress() + VkDeviceSize(meshes.firstTriangle[m]) * 12;
    prepare(level, m, VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, static_cast<uint32_t>(mesh.triangles.size()),
            "mesh BLAS", bottom_[m]);
  }
  return level;
}

// The top level: the instances, custom index = their id.
RayQueryScene::LevelBuilds RayQueryScene::topLevel(const SceneDesc& scene) {
  std::vector<VkAccelerationStructureInstanceKHR> instances;
  for (uint32_t i = 0; i < scene.meshInstances.size(); ++i) {
    const MeshInstanceDesc& inst = scene.meshInstances[i];
    VkAccelerationStructureInstanceKHR vi{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) vi.transform.matrix[r][c] = static_cast<float>(inst.worldFromObject[c][r]);
    vi.instanceCustomIndex = i;
    vi.mask = 0xff;
    vi.flags = VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR;
    VkAccelerationStructureDeviceAddressInfoKHR addressInfo{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR};
    addressInfo.accelerationStructure = bottom_[inst.mesh].handle;
    vi.accelerationStructureReference = address_(ctx_.device(), &addressInfo);
    instances.push_back(vi);
  }
  instances_ = Buffer(ctx_, instances.size() * sizeof(instances[0]),
                      VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR |
                          VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT,
                      MemoryUse::Upload, "mesh TLAS instances");
  instances_.write(instances.data(), instances.size() * sizeof(instances[0]));
  LevelBuilds level(1);
  VkAccelerationStructureGeometryKHR& g = level.geometries[0];
  g = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
  g.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
  g.geometry.instances = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR};
  g.geometry.instances.data.deviceAddress = instances_.deviceAddress();
  prepare(level, 0, VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, static_cast<uint32_t>(instances.size()), "mesh TLAS",
          top_);
  return level;
}

void RayQueryScene::buildAll(const SceneDesc& scene, const MeshLayout& meshes, const Buffer& vertices,
                             const Buffer& indices, VkDeviceSize scratchAlign) {
  Stopwatch watch;
  LevelBuilds bottom = bottomLevels(scene, meshes, vertices, indices);
  LevelBuilds top = topLevel(scene);
  // One scratch buffer, each build at its aligned offset.
  std::vector<VkDeviceSize> offsets;
  VkDeviceSize scratchBytes = 0;
  for (const LevelBuilds* level : {&bottom, &top})
    for (VkDeviceSize bytes : level->scratch) {
      offsets.push_back(scratchBytes);
      scratchBytes = alignUp(scratchBytes + bytes, scratchAlign);
    }
  Buffer scratch(ctx_, scratchBytes + scratchAlign, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT,
                 MemoryUse::Device, "acceleration structure scratch");
  VkDeviceAddress scratchBase = alignUp(scratch.deviceAddress(), scratchAlign);
  size_t next = 0;
  for (LevelBuilds* level : {&bottom, &top})
    for (auto& b : level->builds) b.scratchData.deviceAddress = scratchBase + offsets[next++];
  ctx_.submitAndWait([&](VkCommandBuffer cmd) {
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_ACCELERATION_STRUCTURE_WRITE_BIT_KHR;
    for (LevelBuilds* level : {&bottom, &top}) {
      std::vector<const VkAccelerationStructureBuildRangeInfoKHR*> rangePointers;
      for (auto& r : level->ranges) rangePointers.push_back(&r);
      build_(cmd, static_cast<uint32_t>(level->builds.size()), level->builds.data(), rangePointers.data());
      // The top level reads the bottom levels; the shaders read the top level.
      bool last = level == &top;
      barrier.dstAccessMask = VkAccessFlags(VK_ACCESS_ACCELERATION_STRUCTURE_READ_BIT_KHR) | (last ? VkAccessFlags(VK_ACCESS_SHADER_READ_BIT) : 0u);
      vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ACCELERATION_STRUCTURE_BUILD_BIT_KHR,
                           last ? VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT : VK_PIPELINE_STAGE_ACCELERATION_STRUCTURE_BUILD_BIT_KHR,
                           0, 1, &barrier, 0, nullptr, 0, nullptr);
    }
  });
  buildMs_ = watch.ms();
}

RayQueryScene::Structure RayQueryScene::create(VkAccelerationStructureTypeKHR type, VkDeviceSize size, const char* name) {
  Structure s;  // the caller stores it at once, so release() finds it
  s.storage = Buffer(ctx_, size, VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT,
                     MemoryUse::Device, name);
  VkAccelerationStructureCreateInfoKHR info{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR};
  info.buffer = s.storage.handle();
  info.size = size;
  info.type = type;
  VKM_CHECK(create_(ctx_.device(), &info, nullptr, &s.handle));
  return s;
}

RayQueryScene::~RayQueryScene() { release(); }

void RayQueryScene::release() {
  if (top_.handle) destroy_(ctx_.device(), top_.handle, nullptr);
  top_.handle = VK_NULL_HANDLE;
  for (Structure& s : bottom_)
    if (s.handle) destroy_(ctx_.device(), s.handle, nullptr);
  bottom_.clear();
}

uint64_t RayQueryScene::bytes() const {
  uint64_t total = top_.storage.size() + instances_.size();
  for (const Structure& s : bottom_) total += s.storage.size();
  return total;
}

void RayQueryScene::bind(const ComputeProgram& program) const {
  program.bindAccelerationStructure(VKM_BINDING_MESH_AS, top_.handle);
}

}  // namespace vkm
