#ifndef VKM_SPHERE_GLSL
#define VKM_SPHERE_GLSL
#include "tangent_frame.glsl"
#include "quadratic.glsl"

// Ray-sphere with the discriminant in the stable form a (r^2 - |f_perp|^2) (Haines et al.,
// Ray Tracing Gems ch. 7), so distant rays keep their precision (b^2 - ac cancels catastrophically
// when |f| >> r), and roots c/q, q/a that never subtract nearly equal numbers. A ray that starts
// inside returns the far side.
real intersectSphereRoots(Ray ray, Sphere sphere, real tMin, real tMax, bool cull) {
  vec3r center = vec3r(sphere.centerRadius.xyz);
  real radius = real(sphere.centerRadius.w);
  vec3r f = ray.origin - center;
  vec3r d = ray.direction;
  real a = dot(d, d);
  real h = -dot(f, d);                 // half of -b
  real r2 = radius * radius;
  real c = dot(f, f) - r2;
  if (cull && c > R(0.0) && h <= R(0.0)) return tMax;  // origin outside, sphere behind: the common shadow-ray miss
  vec3r fPerp = f + (h / a) * d;       // f minus its projection on d
  real disc = a * (r2 - dot(fPerp, fPerp));
  return nearestQuadraticRoot(a, h, c, disc, tMin, tMax);
}

// A ray whose segment starts behind its origin (tMin < 0: trace.glsl's transformed records, whose
// rays start at their closest approach to the centre) gets no early miss: rounding along the ray
// can put that origin just outside a sphere it passes through.
real intersectSphere(Ray ray, Sphere sphere, real tMin, real tMax) {
  return intersectSphereRoots(ray, sphere, tMin, tMax, /* cull= */ tMin >= R(0.0));
}

vec3r sphereNormal(Sphere sphere, vec3r p) {
  return (p - vec3r(sphere.centerRadius.xyz)) / real(sphere.centerRadius.w);
}

real sphereCurvature(Sphere sphere, vec3r p, vec3r n) { return R(1.0) / real(sphere.centerRadius.w); }

// u = longitude / 2 pi, v = colatitude / pi (poles at v = 0 and 1).
vec2 sphereUv(Sphere sphere, vec3 p, vec3 n, out float density) {
  vec4 s = vec4(sphere.centerRadius);
  vec3 d = (p - s.xyz) / s.w;
  density = 1.0 / (3.14159265 * s.w);
  return vec2(atan(d.z, d.x) * kInvTwoPi + 0.5, acos(clamp(d.y, -1.0, 1.0)) * (2.0 * kInvTwoPi));
}

#endif
