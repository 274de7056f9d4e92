#ifndef VKM_TRANSFORM_GLSL
#define VKM_TRANSFORM_GLSL

#if VKM_HAS_TRANSFORMS
// World ray to object space. The direction is not renormalised, so t means the same in both.
Ray toObject(Ray ray, uint transformIndex) {
  Transform m = transforms[transformIndex];
  vec3r o = ray.origin, d = ray.direction;
  return Ray(vec3r(dot(vec3r(m.row0.xyz), o) + real(m.row0.w),
                   dot(vec3r(m.row1.xyz), o) + real(m.row1.w),
                   dot(vec3r(m.row2.xyz), o) + real(m.row2.w)),
             vec3r(dot(vec3r(m.row0.xyz), d), dot(vec3r(m.row1.xyz), d), dot(vec3r(m.row2.xyz), d)));
}

vec3r pointToObject(vec3r p, uint transformIndex) {
  Transform m = transforms[transformIndex];
  return vec3r(dot(vec3r(m.row0.xyz), p) + real(m.row0.w), dot(vec3r(m.row1.xyz), p) + real(m.row1.w),
               dot(vec3r(m.row2.xyz), p) + real(m.row2.w));
}

// Object-space normal to world space: multiply by the transpose of objectFromWorld's linear part.
vec3r normalToWorld(vec3r n, uint transformIndex) {
  Transform m = transforms[transformIndex];
  return n.x * vec3r(m.row0.xyz) + n.y * vec3r(m.row1.xyz) + n.z * vec3r(m.row2.xyz);
}
#endif

#endif
