// The scene's meshes: bottom-level arrays by buffer device address (they may be larger than
// maxStorageBufferRange), instances and the top-level BVH in storage buffers.
#ifndef VKM_MESH_BUFFERS_GLSL
#define VKM_MESH_BUFFERS_GLSL
#if VKM_HAS_MESH
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer BvhNodeArray { BvhNode v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer MeshTriangleArray { MeshTriangle v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer MeshInfoArray { MeshTriangleInfo v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer MeshVertexArray { MeshVertex v[]; };

layout(std430, set = 0, binding = VKM_BINDING_MESH_INSTANCES) readonly buffer MeshInstanceBuffer { MeshInstance meshInstances[]; };
layout(std430, set = 0, binding = VKM_BINDING_MESH_TLAS) readonly buffer MeshTlasBuffer { BvhNode tlasNodes[]; };

// Device addresses measured faster on lavapipe than the same arrays bound as storage buffers
// (1M-triangle benchmark: 780 against 983 ms).
#define VKM_MESH_NODE(i) BvhNodeArray(uvec2(scene.meshNodesLo, scene.meshNodesHi)).v[i]
#define VKM_MESH_TRIANGLE(i) MeshTriangleArray(uvec2(scene.meshTrianglesLo, scene.meshTrianglesHi)).v[i]
#define VKM_MESH_INFO(i) MeshInfoArray(uvec2(scene.meshInfosLo, scene.meshInfosHi)).v[i]
#define VKM_MESH_VERTEX(i) MeshVertexArray(uvec2(scene.meshVerticesLo, scene.meshVerticesHi)).v[i]

// The id of the first mesh instance among the primitives.
uint meshPrimitiveBase() {
  return kSphereCount + kPlaneCount + kBoxCount + kDiskCount + kCylinderCount + kConeCount + kSdfCount;
}

// World to an instance's object space (t is kept: the direction is not renormalised).
vec3r instancePoint(MeshInstance inst, vec3r p) {
  return vec3r(dot(vec3r(inst.row0.xyz), p) + real(inst.row0.w), dot(vec3r(inst.row1.xyz), p) + real(inst.row1.w),
               dot(vec3r(inst.row2.xyz), p) + real(inst.row2.w));
}
vec3r instanceVector(MeshInstance inst, vec3r d) {
  return vec3r(dot(vec3r(inst.row0.xyz), d), dot(vec3r(inst.row1.xyz), d), dot(vec3r(inst.row2.xyz), d));
}
// An object-space normal to world space: the transpose of objectFromWorld.
vec3r instanceNormal(MeshInstance inst, vec3r n) {
  return vec3r(inst.row0.xyz) * n.x + vec3r(inst.row1.xyz) * n.y + vec3r(inst.row2.xyz) * n.z;
}

#endif
#endif
