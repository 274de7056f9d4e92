// An affine map given by the rows of its 3x4 part (row i's w is the translation), as Transform and
// MeshInstance store objectFromWorld (engine/gpu/affine_rows.h packs them): points, vectors, and
// normals back by the transpose of the linear part.
#ifndef VKM_AFFINE_GLSL
#define VKM_AFFINE_GLSL
#include "precision.glsl"

vec3r affinePoint(real4 r0, real4 r1, real4 r2, vec3r p) {
  return vec3r(dot(vec3r(r0.xyz), p) + real(r0.w), dot(vec3r(r1.xyz), p) + real(r1.w), dot(vec3r(r2.xyz), p) + real(r2.w));
}

vec3r affineVector(real4 r0, real4 r1, real4 r2, vec3r d) {
  return vec3r(dot(vec3r(r0.xyz), d), dot(vec3r(r1.xyz), d), dot(vec3r(r2.xyz), d));
}

// The transpose of the linear part times n: an object-space normal to world space.
vec3r affineTransposeVector(real4 r0, real4 r1, real4 r2, vec3r n) {
  return n.x * vec3r(r0.xyz) + n.y * vec3r(r1.xyz) + n.z * vec3r(r2.xyz);
}

#endif
