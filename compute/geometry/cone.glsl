#ifndef VKM_CONE_GLSL
#define VKM_CONE_GLSL
#include "cylinder.glsl"

// Capped frustum with radius r0 at the base and r1 at the top (r1 = 0: a pointed cone). The side
// is |p_perp|^2 = (r0 + k y)^2 with k = (r1 - r0) / height, a quadratic in t. Its discriminant
// h^2 - a c has no cancellation-free form like the sphere's, so the quadratic is solved from the
// ray's closest approach to the frustum's middle (t = tShift + s): there |o| is of the cone's
// size, and the hit's error stays a few roundoffs of |o + t d| however far the ray started (from
// the origin it was (|o|^2 / r) roundoffs: 16 were not enough for a camera 10 radii away).
real intersectCone(Ray ray, Cone cone, real tMin, real tMax) {
  vec3r axis = vec3r(cone.axisHeight.xyz);
  real height = real(cone.axisHeight.w);
  real r0 = real(cone.baseRadius.w);
  real r1 = real(cone.topRadius.x);
  real k = (r1 - r0) / height;
  vec3r base = vec3r(cone.baseRadius.xyz);
  real tShift = dot(base + R(0.5) * height * axis - ray.origin, ray.direction) / dot(ray.direction, ray.direction);
  vec3r o = (ray.origin + tShift * ray.direction) - base;
  tMin -= tShift;
  real tEnd = tMax - tShift;
  real oa = dot(o, axis);
  real da = dot(ray.direction, axis);
  vec3r op = o - oa * axis;
  vec3r dp = ray.direction - da * axis;
  real w = r0 + k * oa;               // radius at the origin's axial position
  real wd = k * da;
  real a = dot(dp, dp) - wd * wd;
  real h = -(dot(op, dp) - w * wd);   // half of -b
  real c = dot(op, op) - w * w;
  real best = tEnd;
  real roots[2] = real[2](tEnd, tEnd);
  if (abs(a) > VKM_REAL_EPSILON * VKM_REAL_EPSILON * dot(ray.direction, ray.direction)) {
    real disc = h * h - a * c;
    if (disc >= R(0.0)) {
      real q = h + (h >= R(0.0) ? sqrt(disc) : -sqrt(disc));
      roots[0] = q / a;
      roots[1] = q != R(0.0) ? c / q : roots[0];
    }
  } else if (h != R(0.0)) {
    roots[0] = c / (R(2.0) * h);      // ray parallel to a generator line: one root
  }
  for (int i = 0; i < 2; ++i) {
    real t = roots[i];
    real y = oa + t * da;
    if (t > tMin && t < best && y >= R(0.0) && y <= height) best = t;
  }
  best = min(best, capHit(R(0.0), r0, oa, da, op, dp, tMin, best));
  if (r1 > R(0.0)) best = min(best, capHit(height, r1, oa, da, op, dp, tMin, best));
  return best < tEnd ? best + tShift : tMax;
}

vec3r coneNormal(Cone cone, vec3r p) {
  vec3r axis = vec3r(cone.axisHeight.xyz);
  real height = real(cone.axisHeight.w);
  real r0 = real(cone.baseRadius.w);
  real r1 = real(cone.topRadius.x);
  real k = (r1 - r0) / height;
  vec3r o = p - vec3r(cone.baseRadius.xyz);
  real y = dot(o, axis);
  vec3r radial = o - y * axis;
  real rho = length(radial);
  real sideDistance = abs(rho - (r0 + k * y)) / sqrt(R(1.0) + k * k);
  real baseDistance = abs(y);
  real topDistance = r1 > R(0.0) ? abs(height - y) : VKM_REAL_MAX;
  if (baseDistance <= sideDistance && baseDistance <= topDistance) return -axis;
  if (topDistance <= sideDistance) return axis;
  if (rho == R(0.0)) return axis;     // the apex
  return normalize(radial / rho - k * axis);
}

// The side: half of cos(slope) / rho at the point; the caps are flat.
real coneCurvature(Cone cone, vec3r p, vec3r n) {
  vec3r axis = vec3r(cone.axisHeight.xyz);
  if (all(equal(n, axis)) || all(equal(n, -axis))) return R(0.0);
  vec3r o = p - vec3r(cone.baseRadius.xyz);
  real rho = length(o - dot(o, axis) * axis);
  return R(0.5) * length(n - dot(n, axis) * axis) / max(rho, R(1e-30));
}

// As the cylinder's.
vec2 coneUv(Cone cone, vec3 p, vec3 n, out float density) {
  density = max(kInvTwoPi / float(max(cone.baseRadius.w, cone.topRadius.x)), 1.0 / float(cone.axisHeight.w));
  return polarUV(p - vec3(cone.baseRadius.xyz), vec3(cone.axisHeight.xyz), float(cone.axisHeight.w));
}

#endif
