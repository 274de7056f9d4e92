#include "gpu/mesh_packing.h"

#include <array>
#include <bit>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "core/error.h"
#include "gpu/affine_rows.h"
#include "gpu/layout.h"
#include "mesh/triangle_mesh.h"

namespace vkm {
namespace {

using F4 = gpu::LayoutF::f32x4;
using GpuNode = gpu::LayoutF::BvhNode;

F4 f4(glm::vec3 v, uint32_t bits) { return {v.x, v.y, v.z, std::bit_cast<float>(bits)}; }
F4 f4(glm::vec3 v, float w = 0) { return {v.x, v.y, v.z, w}; }

// Flattens a binary BVH depth first, the left child right after its parent, each node written
// by `write(leftBox, leftRef, rightBox, rightRef)`. Leaves refer to `leafBase` + their first
// primitive in leaf order, or with `byId` (leaves of one primitive) to the primitive's own id.
template <typename Write>
uint32_t flatten(const Bvh& bvh, uint32_t nodeBase, uint32_t leafBase, bool byId, Write&& write) {
  auto leafRef = [&](const BvhNode& leaf) {
    uint32_t first = byId ? bvh.primitives[leaf.first] : leafBase + leaf.first;
    if (first > VKM_BVH_FIRST_MASK || leaf.count > kBvhMaxLeafSize)
      fail(ErrorKind::Input, "meshes: more than " + std::to_string(VKM_BVH_FIRST_MASK + 1u) + " triangles in one scene");
    return VKM_BVH_LEAF | ((leaf.count - 1) << VKM_BVH_COUNT_SHIFT) | first;
  };
  struct Slot {
    Aabb left, right;
    uint32_t leftRef = 0, rightRef = 0;
  };
  std::vector<Slot> slots;
  slots.reserve(bvh.nodes.size() / 2 + 1);  // a node a pair of children
  const BvhNode& root = bvh.nodes[0];
  if (root.leaf()) {  // a tiny mesh: one node with the leaf left and nothing right
    slots.push_back({root.bounds, root.bounds, leafRef(root), VKM_BVH_EMPTY});
  } else {
    auto emit = [&](const BvhNode& node, auto&& self) -> uint32_t {
      uint32_t index = static_cast<uint32_t>(slots.size());
      slots.emplace_back();
      const BvhNode& l = bvh.nodes[node.first];
      const BvhNode& r = bvh.nodes[node.first + 1];
      uint32_t lref = l.leaf() ? leafRef(l) : self(l, self);
      uint32_t rref = r.leaf() ? leafRef(r) : self(r, self);
      slots[index] = {l.bounds, r.bounds, lref, rref};
      return nodeBase + index;
    };
    emit(root, emit);
  }
  for (const Slot& s : slots) write(s.left, s.leftRef, s.right, s.rightRef);
  return nodeBase;  // the root comes first
}

// A node of both children's float boxes.
void writeFloatNode(Bytes& out, const Aabb& l, uint32_t lref, const Aabb& r, uint32_t rref) {
  appendBytes(out, GpuNode{f4(l.min, lref), f4(l.max, rref), f4(r.min), f4(r.max)});
}

}  // namespace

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

PackedMeshes packMeshes(const SceneDesc& scene, bool withIndices) {
  PackedMeshes out;
  // Every array reserved once (nodes by their bound: a BVH over n triangles has at most n nodes,
  // each holding both children), so the appends below never reallocate.
  size_t triangles = 0, vertices = 0;
  for (const MeshDesc& desc : scene.meshes) {
    triangles += desc.mesh->triangles.size();
    vertices += desc.mesh->positions.size();
  }
  out.nodes.reserve(triangles * sizeof(GpuNode));
  out.triangles.reserve(triangles * sizeof(gpu::LayoutF::MeshTriangle));
  out.infos.reserve(triangles * sizeof(gpu::LayoutF::MeshTriangleInfo));
  if (withIndices) out.indices.reserve(triangles * sizeof(glm::uvec3));
  out.vertices.reserve(vertices * sizeof(gpu::LayoutF::MeshVertex));
  uint32_t vertexBase = 0, triangleBase = 0, nodeBase = 0;
  for (const MeshDesc& desc : scene.meshes) {
    const TriangleMesh& mesh = *desc.mesh;
    for (const glm::uvec3& tri : mesh.triangles)
      if (std::max({tri.x, tri.y, tri.z}) >= mesh.positions.size())
        fail(ErrorKind::Input, mesh.source + ": a triangle uses a vertex the mesh does not have");
    std::vector<Aabb> boxes(mesh.triangles.size());
    Aabb meshBounds;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const glm::uvec3& tri = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) boxes[t].grow(mesh.positions[tri[k]]);
      meshBounds.grow(boxes[t]);
    }
    Bvh bvh = buildBvh(boxes, {.quality = scene.quality.bvhQuality, .threads = 0});
    out.buildMs += bvh.buildMs;
    out.maxDepth = std::max(out.maxDepth, bvh.depth);
    out.firstVertex.push_back(vertexBase);
    out.firstTriangle.push_back(triangleBase);
    out.bounds.push_back(meshBounds);

    size_t before = out.nodes.size() / sizeof(GpuNode);
    out.roots.push_back(flatten(bvh, nodeBase, triangleBase, false, [&](const Aabb& l, uint32_t lref, const Aabb& r, uint32_t rref) {
      writeFloatNode(out.nodes, l, lref, r, rref);
    }));
    nodeBase += static_cast<uint32_t>(out.nodes.size() / sizeof(GpuNode) - before);

    bool flat = mesh.normals.empty();
    for (uint32_t t : bvh.primitives) {
      const glm::uvec3& tri = mesh.triangles[t];
      gpu::LayoutF::MeshTriangle g{f4(mesh.positions[tri.x], triangleBase + t), f4(mesh.positions[tri.y]),
                                   f4(mesh.positions[tri.z])};
      appendBytes(out.triangles, g);
    }
    // A triangle with a vertex without a usable normal (zero, or not finite in the file) is
    // shaded flat: interpolating towards it would bend the normal.
    auto usable = [&](uint32_t v) {
      const glm::vec3& n = mesh.normals[v];
      return std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) && glm::dot(n, n) > 0;
    };
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const glm::uvec3& tri = mesh.triangles[t];
      bool triangleFlat = flat || !usable(tri.x) || !usable(tri.y) || !usable(tri.z);
      uint32_t material = desc.materials[mesh.triangleMaterial[t]] | (triangleFlat ? VKM_MESH_FLAT : 0u);
      appendBytes(out.infos, gpu::LayoutF::MeshTriangleInfo{vertexBase + tri.x, vertexBase + tri.y, vertexBase + tri.z, material});
      if (withIndices) appendBytes(out.indices, glm::uvec3(tri));
    }
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      glm::vec2 uv = mesh.uvs.empty() ? glm::vec2(0) : mesh.uvs[v];
      glm::vec3 n = flat || !usable(uint32_t(v)) ? glm::vec3(0) : mesh.normals[v];
      appendBytes(out.vertices, gpu::LayoutF::MeshVertex{f4(mesh.positions[v], uv.x), f4(n, uv.y)});
    }
    vertexBase += static_cast<uint32_t>(mesh.positions.size());
    triangleBase += static_cast<uint32_t>(mesh.triangles.size());
  }
  out.triangleCount = triangleBase;
  out.nodeCount = nodeBase;
  return out;
}

template <typename L>
PackedInstances packInstancesIn(const SceneDesc& scene, const PackedMeshes& meshes) {
  std::vector<Aabb> boxes;
  for (const MeshInstanceDesc& inst : scene.meshInstances)
    boxes.push_back(transformBounds(meshes.bounds[inst.mesh], inst.worldFromObject));
  PackedInstances out;
  // Leaves of one instance each, referring to it by id: the instance array stays in scene order.
  Bvh top = buildBvh(boxes, {.quality = BvhQuality::High, .threads = 1, .maxLeafSize = 1});
  out.depth = top.depth;
  flatten(top, 0, 0, true, [&](const Aabb& l, uint32_t lref, const Aabb& r, uint32_t rref) {
    writeFloatNode(out.tlasNodes, l, lref, r, rref);
  });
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

PackedInstances packInstances(const SceneDesc& scene, const PackedMeshes& meshes, Precision precision) {
  if (scene.meshInstances.empty()) return {};
  return precision == Precision::Double ? packInstancesIn<gpu::LayoutD>(scene, meshes)
                                        : packInstancesIn<gpu::LayoutF>(scene, meshes);
}

}  // namespace vkm
