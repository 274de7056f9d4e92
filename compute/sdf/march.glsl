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

// Per invocation: Lipschitz witnesses of its marches (render.comp adds them to VKM_COUNTER_SDF_OVERSHOOTS).
uint gSdfOvershoots = 0u;

#if VKM_SDF_STATS
// Per invocation: what its marches cost (written to the per-pixel statistics by the pass).
uint gSdfSteps = 0u, gSdfMarches = 0u, gSdfLimitHits = 0u, gSdfMaxSteps = 0u;
void recordMarch(uint steps, bool limit) {
  gSdfSteps += steps;
  ++gSdfMarches;
  gSdfLimitHits += limit ? 1u : 0u;
  gSdfMaxSteps = max(gSdfMaxSteps, steps);
}
#define VKM_RECORD_MARCH(steps, limit) recordMarch(steps, limit)
#else
#define VKM_RECORD_MARCH(steps, limit)
#endif

// Hit threshold at distance t along a unit ray: relative to t (the pixel footprint), never below
// the user's absolute floor, nor below a few roundoffs of t (the point o + t d is known no better;
// a smaller threshold would stall the march). No fixed floor: the scene's scale does not matter.
real sdfThreshold(real t) {
  return max(max(real(scene.quality.z), R(8.0) * VKM_REAL_ROUNDOFF) * t, real(scene.cutoffs.x));
}

// What an evaluation of object i's distance along `ray` is known to: a few roundoffs of the
// points' distance from the object's anchor (its code measures from there), beyond sdfThreshold.
real sdfEvaluationFloor(uint i, Ray ray) {
  return R(8.0) * VKM_REAL_ROUNDOFF * length(ray.origin - vec3r(sdfObjects[i].bound.xyz));
}

// The part [t0, t1] of [tMin, min(tMax, max distance)] inside object i's bounding sphere, grown
// by `margin`; false when the ray misses it.
bool sdfSegment(uint i, Ray ray, real tMin, real tMax, real margin, out real t0, out real t1) {
  vec4r bound = vec4r(sdfObjects[i].bound);
  t0 = tMin;
  t1 = min(tMax, real(scene.quality.w));
  if (bound.w < R(0.0)) return t0 <= t1;
  vec3r f = ray.origin - bound.xyz;
  real radius = bound.w + margin;
  real b = dot(f, ray.direction);
  real c = dot(f, f) - radius * radius;
  real disc = b * b - c;
  if (disc < R(0.0)) return false;
  real s = sqrt(disc);
  t0 = max(t0, -b - s);
  t1 = min(t1, -b + s);
  return t0 <= t1;
}

// The first hit of object i on (tMin, tMax) of a unit-direction ray, or tMax.
real marchSdf(uint i, Ray ray, real tMin, real tMax) {
  real t0, t1;
  if (!sdfSegment(i, ray, tMin, tMax, R(0.0), t0, t1)) return tMax;
  real stepScale = real(sdfObjects[i].params.x);
  real omega = real(sdfObjects[i].params.y);
  real t = t0, stepLength = R(0.0), previousRadius = R(0.0), previousSigned = R(-1.0), result = tMax;
  real floorDistance = sdfEvaluationFloor(i, ray);
  // The bound's exit widened by the threshold: a surface on the bound (a camera inside an SDF
  // sphere sees its far wall there) is still found.
  if (sdfObjects[i].bound.w >= R(0.0)) t1 = min(t1 + max(sdfThreshold(t1), floorDistance), min(tMax, real(scene.quality.w)));
  bool plainStep = false;
  uint step = 0u, evaluations = 0u;
  for (; step < kSdfMaxSteps; ++step) {
    if (t > t1) {
      // A relaxed step may have jumped over a thin feature and out of the bound at once: redo it
      // unrelaxed before giving up.
      if (omega <= R(1.0) || stepLength <= R(0.0)) break;
      t -= stepLength - stepLength / omega;
      stepLength /= omega;
      omega = R(1.0);
      if (t > t1) break;
    }
    real signedDistance = sdfDistance(i, rayAt(ray, t));
    real radius = abs(signedDistance);
    real threshold = max(sdfThreshold(t), floorDistance);
    ++evaluations;
    // A witness that the object's distance overestimates (its step_scale is too large): a plain,
    // unrelaxed step from outside landed inside, beyond the threshold. Counted, not hidden.
    if (plainStep && previousSigned > R(0.0) && signedDistance < -threshold) ++gSdfOvershoots;
    bool overshot = omega > R(1.0) && radius + previousRadius < stepLength;
    if (overshot) {
      stepLength -= omega * stepLength;  // back inside the last safe sphere
      omega = R(1.0);
      plainStep = false;
    } else {
      if (radius < threshold) {
        if (t > tMin) result = t;
        break;
      }
      // Never shorter than two roundoffs of t: t + step must move.
      stepLength = max(radius * stepScale * omega, R(2.0) * VKM_REAL_ROUNDOFF * t);
      plainStep = omega <= R(1.0);
    }
    previousRadius = radius;
    previousSigned = signedDistance;
    t += stepLength;
  }
  VKM_RECORD_MARCH(evaluations, step == kSdfMaxSteps);
  return result;  // at the step limit: no hit
}

// Soft shadow of object i over the shadow segment (tMin, tMax): 0 where the segment hits it, and
// in the penumbra the distance-ratio estimate min k d / t (Quilez; with Aaltonen's refinement, d
// the closest approach between two steps), smoothed. k is the light's penumbra factor: larger is
// harder. No over-relaxation: every sample near the surface counts. Its bound grows by what the
// penumbra can reach, so the shadow does not end at the bounding sphere.
real sdfSoftVisibility(uint i, Ray ray, real tMin, real tMax, real k) {
  vec4r bound = vec4r(sdfObjects[i].bound);
  real margin = bound.w < R(0.0) ? R(0.0) : (length(ray.origin - bound.xyz) + bound.w) / k;
  real t0, t1;
  if (!sdfSegment(i, ray, tMin, tMax, margin, t0, t1)) return R(1.0);
  real stepScale = real(sdfObjects[i].params.x);
  real visibility = R(1.0), previous = VKM_REAL_MAX, t = t0;
  real floorDistance = sdfEvaluationFloor(i, ray);
  uint step = 0u, evaluations = 0u;
  for (; step < kSdfMaxSteps && t <= t1; ++step) {
    real h = sdfDistance(i, rayAt(ray, t));
    ++evaluations;
    if (h < max(sdfThreshold(t), floorDistance)) {
      visibility = R(0.0);
      break;
    }
    real y = previous == VKM_REAL_MAX ? R(0.0) : h * h / (R(2.0) * previous);
    real d = sqrt(max(h * h - y * y, R(0.0)));
    visibility = min(visibility, k * d / max(t - y, R(1e-30)));
    previous = h;
    t += max(h * stepScale, R(2.0) * VKM_REAL_ROUNDOFF * t);
  }
  VKM_RECORD_MARCH(evaluations, step == kSdfMaxSteps);
  visibility = clamp(visibility, R(0.0), R(1.0));
  return visibility * visibility * (R(3.0) - R(2.0) * visibility);
}

// Outward normal of object i at p, epsilon `eps` (from the hit threshold, so it scales with the
// distance): central differences (6 evaluations) or the tetrahedron technique (4).
vec3r sdfNormal(uint i, vec3r p, real eps) {
  // One evaluation site in a loop, not 4 or 6 inlined copies of the scene's SDF code.
  vec3r n = vec3r(0);
#if VKM_SDF_CENTRAL_NORMALS
  for (int k = 0; k < 6; ++k) {
    vec3r axis = vec3r(k >> 1 == 0 ? R(1.0) : R(0.0), k >> 1 == 1 ? R(1.0) : R(0.0), k >> 1 == 2 ? R(1.0) : R(0.0));
    vec3r d = (k & 1) == 0 ? axis : -axis;
    n += d * sdfDistance(i, p + d * eps);
  }
#else
  for (int k = 0; k < 4; ++k) {
    vec3r d = vec3r(k == 0 || k == 3 ? R(1.0) : R(-1.0), k >= 2 ? R(1.0) : R(-1.0), k == 1 || k == 3 ? R(1.0) : R(-1.0));
    n += d * sdfDistance(i, p + d * eps);
  }
#endif
  // A zero gradient (eps below what the evaluation resolves, or a degenerate point): any unit normal
  // beats NaN.
  return dot(n, n) > R(0.0) ? normalize(n) : vec3r(0, 1, 0);
}
#endif
#endif
