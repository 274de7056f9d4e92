#ifndef VKM_TRANSFORM_GLSL
#define VKM_TRANSFORM_GLSL

#include "../common/affine.glsl"

#if VKM_HAS_TRANSFORMS
// World ray to object space. The direction is not renormalised, so t means the same in both.
Ray toObject(Ray ray, uint transformIndex) {
  Transform m = transforms[transformIndex];
  return Ray(affinePoint(m.row0, m.row1, m.row2, ray.origin), affineVector(m.row0, m.row1, m.row2, ray.direction));
}

vec3r pointToObject(vec3r p, uint transformIndex) {
  Transform m = transforms[transformIndex];
  return affinePoint(m.row0, m.row1, m.row2, p);
}

// Object-space normal to world space: multiply by the transpose of objectFromWorld's linear part.
vec3r normalToWorld(vec3r n, uint transformIndex) {
  Transform m = transforms[transformIndex];
  return affineTransposeVector(m.row0, m.row1, m.row2, n);
}
#endif

#endif
