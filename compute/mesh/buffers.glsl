// The scene's meshes: bottom-level arrays by buffer device address (they may be larger than
// maxStorageBufferRange) or, for nodes and triangles, as texel buffers (VKM_MESH_TEXELS);
// instances and the top-level BVH in storage buffers.
#ifndef VKM_MESH_BUFFERS_GLSL
#define VKM_MESH_BUFFERS_GLSL
#if VKM_HAS_MESH
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require
#include "../common/affine.glsl"

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer BvhNodeArray { BvhNode v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer BvhWideNodeArray { BvhWideNode v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer MeshTriangleArray { MeshTriangle v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer MeshInfoArray { MeshTriangleInfo v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer MeshVertexArray { MeshVertex v[]; };

layout(std430, set = 0, binding = VKM_BINDING_MESH_INSTANCES) readonly buffer MeshInstanceBuffer { MeshInstance meshInstances[]; };
layout(std430, set = 0, binding = VKM_BINDING_MESH_TLAS) readonly buffer MeshTlasBuffer { BvhNode tlasNodes[]; };

#if VKM_MESH_TEXELS
// The traversal's two hot arrays as RGBA32F texel buffers (a node, binary or wide, is 4 texels):
// on lavapipe a texelFetch loads a texel per lane with vector code, where a load by device address
// becomes eight scalar loads (and a storage-buffer load adds a bounds check to each); 1M-triangle
// benchmark: 1.6x faster.
// textureBuffer, not samplerBuffer: a fetch needs no sampler (and SPIR-V frowns on sampled buffer images).
#extension GL_EXT_samplerless_texture_functions : require
layout(set = 0, binding = VKM_BINDING_MESH_NODE_TEXELS) uniform textureBuffer meshNodeTexels;
layout(set = 0, binding = VKM_BINDING_MESH_TRIANGLE_TEXELS) uniform textureBuffer meshTriangleTexels;
BvhNode meshNodeTexel(uint i) {
  int t = int(i) * 4;
  return BvhNode(texelFetch(meshNodeTexels, t), texelFetch(meshNodeTexels, t + 1), texelFetch(meshNodeTexels, t + 2),
                 texelFetch(meshNodeTexels, t + 3));
}
BvhWideNode meshWideNodeTexel(uint i) {
  int t = int(i) * 4;
  return BvhWideNode(texelFetch(meshNodeTexels, t), texelFetch(meshNodeTexels, t + 1),
                     texelFetch(meshNodeTexels, t + 2), texelFetch(meshNodeTexels, t + 3));
}
MeshTriangle meshTriangleTexel(uint i) {
  int t = int(i) * 3;
  return MeshTriangle(texelFetch(meshTriangleTexels, t), texelFetch(meshTriangleTexels, t + 1),
                      texelFetch(meshTriangleTexels, t + 2));
}
#define VKM_MESH_NODE(i) meshNodeTexel(i)
#define VKM_MESH_WIDE_NODE(i) meshWideNodeTexel(i)
#define VKM_MESH_TRIANGLE(i) meshTriangleTexel(i)
#else
// Device addresses measured faster on lavapipe than the same arrays bound as storage buffers
// (1M-triangle benchmark: 780 against 983 ms).
#define VKM_MESH_NODE(i) BvhNodeArray(uvec2(scene.meshNodesLo, scene.meshNodesHi)).v[i]
#define VKM_MESH_WIDE_NODE(i) BvhWideNodeArray(uvec2(scene.meshNodesLo, scene.meshNodesHi)).v[i]
#define VKM_MESH_TRIANGLE(i) MeshTriangleArray(uvec2(scene.meshTrianglesLo, scene.meshTrianglesHi)).v[i]
#endif
#define VKM_MESH_INFO(i) MeshInfoArray(uvec2(scene.meshInfosLo, scene.meshInfosHi)).v[i]
#define VKM_MESH_VERTEX(i) MeshVertexArray(uvec2(scene.meshVerticesLo, scene.meshVerticesHi)).v[i]

// The id of the first mesh instance among the primitives.
uint meshPrimitiveBase() {
#define VKM_PLUS_KIND_COUNT(ID, Kind, kind, KIND, array, ANCHOR) VKM_KIND_COUNT(ID, Kind) +
  return VKM_ANALYTIC_KINDS(VKM_PLUS_KIND_COUNT) kSdfCount;
}

// World to an instance's object space (t is kept: the direction is not renormalised).
vec3r instancePoint(MeshInstance inst, vec3r p) { return affinePoint(inst.row0, inst.row1, inst.row2, p); }
vec3r instanceVector(MeshInstance inst, vec3r d) { return affineVector(inst.row0, inst.row1, inst.row2, d); }
// An object-space normal to world space: the transpose of objectFromWorld.
vec3r instanceNormal(MeshInstance inst, vec3r n) { return affineTransposeVector(inst.row0, inst.row1, inst.row2, n); }

#endif
#endif
