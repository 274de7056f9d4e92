#ifndef VKM_PLANE_GLSL
#define VKM_PLANE_GLSL
#include "tangent_frame.glsl"

real intersectPlane(Ray ray, Plane plane, real tMin, real tMax) {
  vec3r n = vec3r(plane.normalOffset.xyz);
  real denom = dot(n, ray.direction);
  if (denom == R(0.0)) return tMax;    // parallel: no hit, even for a ray inside the plane
  real t = (real(plane.normalOffset.w) - dot(n, ray.origin)) / denom;
  return (t > tMin && t < tMax) ? t : tMax;
}

// Planes are never transformed (placement folds every transform into the record).

vec3r planeNormal(Plane plane, vec3r p) { return vec3r(plane.normalOffset.xyz); }

real planeCurvature(Plane plane, vec3r p, vec3r n) { return R(0.0); }

// World distances along a tangent frame of the normal (u along x for a floor), from the scene's
// coordinate 0.
vec2 planeUv(Plane plane, vec3 p, vec3 n, out float density) {
  vec3 t1, t2;
  tangentFrame(vec3(plane.normalOffset.xyz), t1, t2);
  density = 1.0;
  return vec2(dot(p, t1), dot(p, t2)) + vec2(plane.uvOrigin.xy);
}

#endif
