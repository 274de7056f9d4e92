#include "gpu/mesh_packing.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "cache/disk_cache.h"
#include "core/error.h"
#include "core/threads.h"
#include "core/timer.h"
#include "gpu/affine_rows.h"
#include "gpu/layout.h"
#include "gpu/wide_node.h"
#include "mesh/bvh_cache.h"
#include "mesh/bvh_wide.h"
#include "mesh/triangle_mesh.h"

namespace vkm {
namespace {

using F4 = gpu::LayoutF::f32x4;
using GpuNode = gpu::LayoutF::BvhNode;
using GpuWideNode = gpu::LayoutF::BvhWideNode;
using GpuTriangle = gpu::LayoutF::MeshTriangle;
using GpuInfo = gpu::LayoutF::MeshTriangleInfo;
using GpuVertex = gpu::LayoutF::MeshVertex;

F4 f4(glm::vec3 v, uint32_t bits) { return {v.x, v.y, v.z, std::bit_cast<float>(bits)}; }
F4 f4(glm::vec3 v, float w = 0) { return {v.x, v.y, v.z, w}; }

template <typename T>
T* as(std::span<std::byte> bytes) {
  return reinterpret_cast<T*>(bytes.data());
}

// Leaf references: `leafBase` + the leaf's first primitive in leaf order, or with `byId` (leaves
// of one primitive) the primitive's own id.
uint32_t leafRef(const Bvh& bvh, const BvhNode& leaf, uint32_t leafBase, bool byId) {
  uint32_t first = byId ? bvh.primitives[leaf.first] : leafBase + leaf.first;
  return VKM_BVH_LEAF | ((leaf.count - 1) << VKM_BVH_COUNT_SHIFT) | first;
}

// GPU nodes of a binary BVH: one for the BVH's root when it is a leaf (the leaf left, nothing
// right), else one per interior node holding both children's boxes.
size_t gpuNodeCount(const Bvh& bvh) { return bvh.nodes[0].leaf() ? 1 : (bvh.nodes.size() - 1) / 2; }

// Writes a BVH's GPU nodes to out[0, gpuNodeCount) in the order of its interior nodes (the
// root first; Bvh's nodes are depth first, pairs of children together). Leaves refer to
// `leafBase` + their first primitive in leaf order, or with `byId` (leaves of one primitive) to
// the primitive's own id; interior children to `nodeBase` + their GPU index.
void writeNodes(const Bvh& bvh, uint32_t nodeBase, uint32_t leafBase, bool byId, GpuNode* out) {
  auto leafOf = [&](const BvhNode& leaf) { return leafRef(bvh, leaf, leafBase, byId); };
  const BvhNode& root = bvh.nodes[0];
  if (root.leaf()) {  // a tiny mesh: one node with the leaf left and nothing right
    out[0] = {f4(root.bounds.min, leafOf(root)), f4(root.bounds.max, VKM_BVH_EMPTY), f4(root.bounds.min),
              f4(root.bounds.max)};
    return;
  }
  // Each interior node's GPU index: how many interior nodes come before it.
  std::vector<uint32_t> rank(bvh.nodes.size());
  uint32_t interior = 0;
  for (size_t i = 0; i < bvh.nodes.size(); ++i) {
    rank[i] = interior;
    interior += bvh.nodes[i].leaf() ? 0 : 1;
  }
  auto ref = [&](uint32_t child) {
    const BvhNode& c = bvh.nodes[child];
    return c.leaf() ? leafOf(c) : nodeBase + rank[child];
  };
  parallelFor(bvh.nodes.size(), [&](size_t i) {
    const BvhNode& n = bvh.nodes[i];
    if (n.leaf()) return;
    const Aabb &l = bvh.nodes[n.first].bounds, &r = bvh.nodes[n.first + 1].bounds;
    out[rank[i]] = {f4(l.min, ref(n.first)), f4(l.max, ref(n.first + 1)), f4(r.min), f4(r.max)};
  });
}

// Writes a wide BVH's nodes to out[0, wide.nodes.size()), quantised (gpu/wide_node.h); leaves
// refer to `leafBase` + their first primitive, interior children to `nodeBase` + their index.
void writeWideNodes(const Bvh& bvh, const WideBvh& wide, uint32_t nodeBase, uint32_t leafBase, GpuWideNode* out) {
  parallelFor(wide.nodes.size(), [&](size_t i) {
    const WideBvhNode& w = wide.nodes[i];
    Aabb boxes[kWideBvhArity];
    uint32_t refs[kWideBvhArity];
    for (uint32_t c = 0; c < w.count; ++c) {
      const BvhNode& child = bvh.nodes[w.binary[c]];
      boxes[c] = child.bounds;
      refs[c] = w.wide[c] == kWideLeafChild ? leafRef(bvh, child, leafBase, false) : nodeBase + w.wide[c];
    }
    out[i] = gpu::quantiseWideNode(std::span(boxes, w.count), std::span(refs, w.count));
  });
}

}  // namespace

size_t MeshLayout::nodeBytes() const { return nodeCount * sizeof(GpuNode); }
size_t MeshLayout::triangleBytes() const { return triangleCount * sizeof(GpuTriangle); }
size_t MeshLayout::infoBytes() const { return triangleCount * sizeof(GpuInfo); }
size_t MeshLayout::vertexBytes() const { return vertexCount * sizeof(GpuVertex); }
size_t MeshLayout::indexBytes() const { return triangleCount * sizeof(glm::uvec3); }

Aabb transformBounds(const Aabb& box, const glm::dmat4& m) {
  Aabb out;
  for (int c = 0; c < 8; ++c) {
    glm::dvec3 p((c & 1) ? box.max.x : box.min.x, (c & 2) ? box.max.y : box.min.y, (c & 4) ? box.max.z : box.min.z);
    glm::dvec3 w(m * glm::dvec4(p, 1.0));
    // Round outward so the float box holds the double one.
    out.grow(glm::vec3(std::nextafter(float(w.x), -INFINITY), std::nextafter(float(w.y), -INFINITY),
                       std::nextafter(float(w.z), -INFINITY)));
    out.grow(glm::vec3(std::nextafter(float(w.x), INFINITY), std::nextafter(float(w.y), INFINITY),
                       std::nextafter(float(w.z), INFINITY)));
  }
  return out;
}

MeshBvhs buildMeshBvhs(const SceneDesc& scene) {
  MeshBvhs out;
  MeshLayout& layout = out.layout;
  layout.wide = scene.quality.bvhWidth == 4;
  for (const MeshDesc& desc : scene.meshes) {
    const TriangleMesh& mesh = *desc.mesh;
    const size_t vertices = mesh.positions.size();
    std::vector<Aabb> boxes(mesh.triangles.size());
    std::atomic<bool> valid{true};
    parallelFor(mesh.triangles.size(), [&](size_t t) {
      const glm::uvec3& tri = mesh.triangles[t];
      if (std::max({tri.x, tri.y, tri.z}) >= vertices) {
        valid.store(false, std::memory_order_relaxed);
        return;
      }
      for (int k = 0; k < 3; ++k) boxes[t].grow(mesh.positions[tri[k]]);
    });
    if (!valid) fail(ErrorKind::Input, mesh.source + ": a triangle uses a vertex the mesh does not have");
    Aabb meshBounds;
    for (const Aabb& b : boxes) meshBounds.grow(b);
    bool cached = false;
    Bvh bvh = buildBvhCached(boxes, {.quality = scene.quality.bvhQuality, .threads = 0}, processCache(), cached);
    layout.buildMs += bvh.buildMs;
    layout.cachedBvhs += cached ? 1 : 0;
    layout.roots.push_back(static_cast<uint32_t>(layout.nodeCount));  // the root comes first
    layout.firstVertex.push_back(static_cast<uint32_t>(layout.vertexCount));
    layout.firstTriangle.push_back(static_cast<uint32_t>(layout.triangleCount));
    layout.bounds.push_back(meshBounds);
    if (layout.wide) {
      Stopwatch collapse;
      WideBvh w = collapseToWide(bvh);
      layout.buildMs += collapse.ms();
      layout.maxDepth = std::max(layout.maxDepth, w.depth);
      layout.maxStack = std::max(layout.maxStack, w.maxStack);
      layout.nodeCount += w.nodes.size();
      out.wide.push_back(std::move(w));
    } else {
      layout.maxDepth = std::max(layout.maxDepth, bvh.depth);
      layout.maxStack = std::max(layout.maxStack, bvh.depth);
      layout.nodeCount += gpuNodeCount(bvh);
    }
    layout.triangleCount += mesh.triangles.size();
    layout.vertexCount += vertices;
    out.bvhs.push_back(std::move(bvh));
  }
  if (layout.triangleCount > uint64_t(VKM_BVH_FIRST_MASK) + 1)
    fail(ErrorKind::Input, "meshes: more than " + std::to_string(VKM_BVH_FIRST_MASK + 1u) + " triangles in one scene");
  return out;
}

void writeMeshArrays(const SceneDesc& scene, const MeshBvhs& built, const MeshArrays& out) {
  const MeshLayout& layout = built.layout;
  if (out.nodes.size() != layout.nodeBytes() || out.triangles.size() != layout.triangleBytes() ||
      out.infos.size() != layout.infoBytes() || out.vertices.size() != layout.vertexBytes() ||
      (!out.indices.empty() && out.indices.size() != layout.indexBytes()))
    fail(ErrorKind::Internal, "writeMeshArrays: a destination of the wrong size");
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const MeshDesc& desc = scene.meshes[m];
    const TriangleMesh& mesh = *desc.mesh;
    const Bvh& bvh = built.bvhs[m];
    const uint32_t vertexBase = layout.firstVertex[m], triangleBase = layout.firstTriangle[m];
    if (layout.wide)
      writeWideNodes(bvh, built.wide[m], layout.roots[m], triangleBase, as<GpuWideNode>(out.nodes) + layout.roots[m]);
    else
      writeNodes(bvh, layout.roots[m], triangleBase, false, as<GpuNode>(out.nodes) + layout.roots[m]);

    GpuTriangle* triangles = as<GpuTriangle>(out.triangles) + triangleBase;
    parallelFor(bvh.primitives.size(), [&](size_t k) {
      uint32_t t = bvh.primitives[k];
      const glm::uvec3& tri = mesh.triangles[t];
      triangles[k] = {f4(mesh.positions[tri.x], triangleBase + t), f4(mesh.positions[tri.y]), f4(mesh.positions[tri.z])};
    });
    // A triangle with a vertex without a usable normal (zero, or not finite in the file) is
    // shaded flat: interpolating towards it would bend the normal.
    const bool flat = mesh.normals.empty();
    auto usable = [&](uint32_t v) {
      const glm::vec3& n = mesh.normals[v];
      return std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) && glm::dot(n, n) > 0;
    };
    GpuInfo* infos = as<GpuInfo>(out.infos) + triangleBase;
    glm::uvec3* indices = out.indices.empty() ? nullptr : as<glm::uvec3>(out.indices) + triangleBase;
    parallelFor(mesh.triangles.size(), [&](size_t t) {
      const glm::uvec3& tri = mesh.triangles[t];
      bool triangleFlat = flat || !usable(tri.x) || !usable(tri.y) || !usable(tri.z);
      uint32_t material = desc.materials[mesh.triangleMaterial[t]] | (triangleFlat ? VKM_MESH_FLAT : 0u);
      infos[t] = {vertexBase + tri.x, vertexBase + tri.y, vertexBase + tri.z, material};
      if (indices) indices[t] = tri;
    });
    GpuVertex* vertices = as<GpuVertex>(out.vertices) + vertexBase;
    parallelFor(mesh.positions.size(), [&](size_t v) {
      glm::vec2 uv = mesh.uvs.empty() ? glm::vec2(0) : mesh.uvs[v];
      glm::vec3 n = flat || !usable(uint32_t(v)) ? glm::vec3(0) : mesh.normals[v];
      vertices[v] = {f4(mesh.positions[v], uv.x), f4(n, uv.y)};
    });
  }
}

PackedMeshes packMeshes(const SceneDesc& scene, bool withIndices) {
  MeshBvhs built = buildMeshBvhs(scene);
  PackedMeshes out;
  static_cast<MeshLayout&>(out) = built.layout;
  out.nodes.resize(out.nodeBytes());
  out.triangles.resize(out.triangleBytes());
  out.infos.resize(out.infoBytes());
  out.vertices.resize(out.vertexBytes());
  if (withIndices) out.indices.resize(out.indexBytes());
  writeMeshArrays(scene, built, {out.nodes, out.triangles, out.infos, out.vertices, out.indices});
  return out;
}

template <typename L>
PackedInstances packInstancesIn(const SceneDesc& scene, const MeshLayout& meshes) {
  std::vector<Aabb> boxes;
  for (const MeshInstanceDesc& inst : scene.meshInstances)
    boxes.push_back(transformBounds(meshes.bounds[inst.mesh], inst.worldFromObject));
  PackedInstances out;
  // Leaves of one instance each, referring to it by id: the instance array stays in scene order.
  Bvh top = buildBvh(boxes, {.quality = BvhQuality::High, .threads = 1, .maxLeafSize = 1});
  out.depth = top.depth;
  out.tlasNodes.resize(gpuNodeCount(top) * sizeof(GpuNode));
  writeNodes(top, 0, 0, true, as<GpuNode>(out.tlasNodes));
  for (uint32_t i = 0; i < scene.meshInstances.size(); ++i) {
    const MeshInstanceDesc& inst = scene.meshInstances[i];
    glm::dmat4 objectFromWorld = glm::inverse(inst.worldFromObject);
    typename L::MeshInstance g{};
    g.root = meshes.roots[inst.mesh];
    g.material = inst.material ? *inst.material : VKM_NO_MATERIAL;
    g.firstTriangle = meshes.firstTriangle[inst.mesh];
    g.id = i;  // hits report the scene's order
    auto rows = gpu::affineRows<L>(objectFromWorld);
    g.row0 = rows[0];
    g.row1 = rows[1];
    g.row2 = rows[2];
    appendBytes(out.instances, g);
  }
  return out;
}

PackedInstances packInstances(const SceneDesc& scene, const MeshLayout& meshes, Precision precision) {
  if (scene.meshInstances.empty()) return {};
  return precision == Precision::Double ? packInstancesIn<gpu::LayoutD>(scene, meshes)
                                        : packInstancesIn<gpu::LayoutF>(scene, meshes);
}

}  // namespace vkm
