// Sphere tracing of the scene's signed-distance objects: the march starts where the ray enters
// the object's bounding sphere and stops at a hit (distance below a threshold relative to t: the
// pixel footprint), past the bound or the maximum distance, or at the step limit (a miss).
#ifndef VKM_SDF_MARCH_GLSL
#define VKM_SDF_MARCH_GLSL
#if VKM_HAS_SDF
#include "../common/ray.glsl"
#include "primitives.glsl"
#include "../generated/scene.glsl"

real sdfThreshold(real t) { return max(real(scene.quality.z) * t, R(1e-7)); }

real marchSdf(uint i, Ray ray, real tMin, real tMax) {
  SdfObject object = sdfObjects[i];
  real t0 = tMin, t1 = min(tMax, real(scene.quality.w));
  if (real(object.bound.w) >= R(0.0)) {
    // Ray (unit direction) against the bounding sphere.
    vec3r f = ray.origin - vec3r(object.bound.xyz);
    real b = dot(f, ray.direction);
    real c = dot(f, f) - real(object.bound.w) * real(object.bound.w);
    real disc = b * b - c;
    if (disc < R(0.0)) return tMax;
    real s = sqrt(disc);
    t0 = max(t0, -b - s);
    t1 = min(t1, -b + s);
  }
  real stepScale = real(object.params.x);
  real t = t0;
  for (uint step = 0u; step < kSdfMaxSteps; ++step) {
    if (t > t1) return tMax;
    real d = sdfDistance(i, rayAt(ray, t));
    if (abs(d) < sdfThreshold(t)) return t > tMin ? t : tMax;
    t += abs(d) * stepScale;
  }
  return tMax;  // the step limit: no hit
}

// Outward normal by the tetrahedron technique (4 evaluations), epsilon from the hit threshold.
vec3r sdfNormal(uint i, vec3r p, real eps) {
  const vec2r k = vec2r(R(1.0), R(-1.0));
  return normalize(k.xyy * sdfDistance(i, p + k.xyy * eps) + k.yyx * sdfDistance(i, p + k.yyx * eps) +
                   k.yxy * sdfDistance(i, p + k.yxy * eps) + k.xxx * sdfDistance(i, p + k.xxx * eps));
}
#endif
#endif
