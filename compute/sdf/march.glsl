// Sphere tracing of the scene's signed-distance objects: the march starts where the ray enters
// the object's bounding sphere and stops at a hit (distance below a threshold relative to t: the
// pixel footprint), past the bound or the maximum distance, or at the step limit (a miss).
// Over-relaxation (enhanced sphere tracing, Keinert et al. 2014): steps of omega times the
// distance; when the unbounding spheres of two steps stop overlapping the step overshot, so the
// march steps back and continues with omega = 1. The result is plain sphere tracing's, in fewer
// steps.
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
  real omega = real(object.params.y);
  real t = t0, stepLength = R(0.0), previousRadius = R(0.0);
  for (uint step = 0u; step < kSdfMaxSteps; ++step) {
    if (t > t1) {
      // A relaxed step may have jumped over a thin feature and out of the bound at once: redo it
      // unrelaxed before giving up.
      if (omega <= R(1.0) || stepLength <= R(0.0)) return tMax;
      t -= stepLength - stepLength / omega;
      stepLength /= omega;
      omega = R(1.0);
      if (t > t1) return tMax;
    }
    real radius = abs(sdfDistance(i, rayAt(ray, t)));
    bool overshot = omega > R(1.0) && radius + previousRadius < stepLength;
    if (overshot) {
      stepLength -= omega * stepLength;  // back inside the last safe sphere
      omega = R(1.0);
    } else {
      if (radius < sdfThreshold(t)) return t > tMin ? t : tMax;
      stepLength = radius * stepScale * omega;
    }
    previousRadius = radius;
    t += stepLength;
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
