#ifndef VKM_CAPSULE_GLSL
#define VKM_CAPSULE_GLSL
#include "cylinder.glsl"

// Capsule: every point within `radius` of the segment from `base` along the unit axis for
// `height`; a cylinder's side between two hemispheres. Its surface is the side's points with axial
// coordinate y in [0, height] and the end spheres' points beyond them (y <= 0 at the base, y >=
// height at the top), so the nearest hit is the nearest root of the three quadratics that lies on
// its own piece; a ray from inside finds the far side (refraction). Solved from the ray's closest
// approach to the middle of the segment (t = tShift + s), as the cone, so distant rays keep their
// digits, each quadratic in the stable forms of the sphere and the cylinder.
real capsuleEndRoots(vec3r o, vec3r d, vec3r end, real radius, real tMin, real tBest, real yMin, real yMax,
                     vec3r axis, vec3r base) {
  vec3r f = o - end;
  real a = dot(d, d);
  real h = -dot(f, d);
  vec3r fPerp = f + (h / a) * d;
  real disc = a * (radius * radius - dot(fPerp, fPerp));
  if (disc < R(0.0)) return tBest;
  real c = dot(f, f) - radius * radius;
  real q = h + (h >= R(0.0) ? sqrt(disc) : -sqrt(disc));
  real t0 = q / a;
  real t1 = q != R(0.0) ? c / q : t0;
  for (int k = 0; k < 2; ++k) {
    real t = k == 0 ? t0 : t1;
    real y = dot(o + t * d - base, axis);
    if (t > tMin && t < tBest && y >= yMin && y <= yMax) tBest = t;
  }
  return tBest;
}

real intersectCapsule(Ray ray, Capsule capsule, real tMin, real tMax) {
  vec3r axis = vec3r(capsule.axisHeight.xyz);
  real height = real(capsule.axisHeight.w);
  real radius = real(capsule.baseRadius.w);
  vec3r base = vec3r(capsule.baseRadius.xyz);
  real tShift = dot(base + R(0.5) * height * axis - ray.origin, ray.direction) / dot(ray.direction, ray.direction);
  vec3r origin = ray.origin + tShift * ray.direction;
  tMin -= tShift;
  real tEnd = tMax - tShift;
  // The side: a circle in the plane across the axis.
  vec3r o = origin - base;
  real oa = dot(o, axis);
  real da = dot(ray.direction, axis);
  real best = cylinderSideHit(oa, da, o - oa * axis, ray.direction - da * axis, radius, height, tMin, tEnd);
  // The ends: the base sphere where y <= 0, the top one where y >= height.
  best = capsuleEndRoots(origin, ray.direction, base, radius, tMin, best, -VKM_REAL_MAX, R(0.0), axis, base);
  best = capsuleEndRoots(origin, ray.direction, base + height * axis, radius, tMin, best, height, VKM_REAL_MAX, axis,
                         base);
  return best < tEnd ? best + tShift : tMax;
}

// Away from the nearest point of the segment.
vec3r capsuleNormal(Capsule capsule, vec3r p) {
  vec3r axis = vec3r(capsule.axisHeight.xyz);
  vec3r o = p - vec3r(capsule.baseRadius.xyz);
  real y = clamp(dot(o, axis), R(0.0), real(capsule.axisHeight.w));
  vec3r out_ = o - y * axis;
  real len = length(out_);
  return len > R(0.0) ? out_ / len : axis;
}

// The side: half of 1/r (one curved direction); the ends: 1/r.
real capsuleCurvature(Capsule capsule, vec3r p, vec3r n) {
  vec3r axis = vec3r(capsule.axisHeight.xyz);
  real y = dot(p - vec3r(capsule.baseRadius.xyz), axis);
  real inverseRadius = R(1.0) / real(capsule.baseRadius.w);
  return y > R(0.0) && y < real(capsule.axisHeight.w) ? R(0.5) * inverseRadius : inverseRadius;
}

// u = the angle around the axis / 2 pi, v = the arc length from the bottom pole over the whole
// profile (a quarter circle, the side, a quarter circle) mapped onto [0, 1].
vec2 capsuleUv(Capsule capsule, vec3 p, vec3 n, out float density) {
  vec3 axis = vec3(capsule.axisHeight.xyz);
  float height = float(capsule.axisHeight.w), radius = float(capsule.baseRadius.w);
  vec3 rel = p - vec3(capsule.baseRadius.xyz);
  float quarter = 1.5707963 * radius, total = 2.0 * quarter + height;
  float y = dot(rel, axis), arc;
  if (y < 0.0) arc = quarter - asin(clamp(-y / radius, 0.0, 1.0)) * radius;
  else if (y > height) arc = quarter + height + asin(clamp((y - height) / radius, 0.0, 1.0)) * radius;
  else arc = quarter + y;
  density = max(kInvTwoPi / radius, 1.0 / total);
  return vec2(polarUV(rel, axis, 1.0).x, arc / total);
}

#endif
