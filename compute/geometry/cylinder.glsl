#ifndef VKM_CYLINDER_GLSL
#define VKM_CYLINDER_GLSL
#include "tangent_frame.glsl"
#include "quadratic.glsl"

// Hit of a ray with a cap disk (axial coordinate `y`, radius `radius`), in cylinder coordinates.
real capHit(real y, real radius, real oa, real da, vec3r op, vec3r dp, real tMin, real tMax) {
  if (da == R(0.0)) return tMax;
  real t = (y - oa) / da;
  if (!(t > tMin && t < tMax)) return tMax;
  vec3r q = op + t * dp;
  return dot(q, q) <= radius * radius ? t : tMax;
}

// The nearest root in (tMin, tBest) of the side |p_perp| = radius with axial coordinate in
// [0, height], in cylinder coordinates (oa, op: the origin along and across the axis; da, dp: the
// direction's), with the same stable discriminant as the sphere; tBest where there is none.
real cylinderSideHit(real oa, real da, vec3r op, vec3r dp, real radius, real height, real tMin, real tBest) {
  real a = dot(dp, dp);
  if (a <= R(0.0)) return tBest;
  real h = -dot(op, dp);
  vec3r perp = op + (h / a) * dp;
  real lenPerp = length(perp);
  real disc = a * (radius - lenPerp) * (radius + lenPerp);
  if (disc < R(0.0)) return tBest;
  real q = h + (h >= R(0.0) ? sqrt(disc) : -sqrt(disc));
  real lenO = length(op);
  real c = (lenO - radius) * (lenO + radius);
  real t0 = q / a;
  real t1 = q != R(0.0) ? c / q : t0;
  for (int k = 0; k < 2; ++k) {
    real t = k == 0 ? t0 : t1;
    real y = oa + t * da;
    if (t > tMin && t < tBest && y >= R(0.0) && y <= height) tBest = t;
  }
  return tBest;
}

// Capped cylinder: the side is a 2-D circle in the plane perpendicular to the axis, solved with the
// same stable discriminant as the sphere; side roots outside [0, height] are rejected.
real intersectCylinder(Ray ray, Cylinder cyl, real tMin, real tMax) {
  vec3r axis = vec3r(cyl.axisHeight.xyz);
  real height = real(cyl.axisHeight.w);
  real radius = real(cyl.baseRadius.w);
  vec3r o = ray.origin - vec3r(cyl.baseRadius.xyz);
  real oa = dot(o, axis);
  real da = dot(ray.direction, axis);
  vec3r op = o - oa * axis;
  vec3r dp = ray.direction - da * axis;
  real best = cylinderSideHit(oa, da, op, dp, radius, height, tMin, tMax);
  best = min(best, capHit(R(0.0), radius, oa, da, op, dp, tMin, best));
  best = min(best, capHit(height, radius, oa, da, op, dp, tMin, best));
  return best;
}

vec3r cylinderNormal(Cylinder cyl, vec3r p) {
  vec3r axis = vec3r(cyl.axisHeight.xyz);
  real height = real(cyl.axisHeight.w);
  real radius = real(cyl.baseRadius.w);
  vec3r o = p - vec3r(cyl.baseRadius.xyz);
  real y = dot(o, axis);
  vec3r radial = o - y * axis;
  real rho = length(radial);
  // Whichever surface the point is closest to, relative to the cylinder's size.
  real capDistance = min(abs(y), abs(height - y));
  if (capDistance < abs(radius - rho) || rho == R(0.0)) return y < R(0.5) * height ? -axis : axis;
  return radial / rho;
}

// The side's one curved direction: half of 1/r; the caps are flat.
real cylinderCurvature(Cylinder cyl, vec3r p, vec3r n) {
  vec3r axis = vec3r(cyl.axisHeight.xyz);
  return abs(dot(n, axis)) > R(0.5) ? R(0.0) : R(0.5) / real(cyl.baseRadius.w);
}

// u = the angle around the axis / 2 pi, v = the height / the length; the caps likewise.
vec2 cylinderUv(Cylinder cyl, vec3 p, vec3 n, out float density) {
  density = max(kInvTwoPi / float(cyl.baseRadius.w), 1.0 / float(cyl.axisHeight.w));
  return polarUV(p - vec3(cyl.baseRadius.xyz), vec3(cyl.axisHeight.xyz), float(cyl.axisHeight.w));
}

#endif
