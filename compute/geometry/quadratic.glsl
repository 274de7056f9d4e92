#ifndef VKM_QUADRATIC_GLSL
#define VKM_QUADRATIC_GLSL

// Roots of a t^2 - 2 h t + c = 0 given its discriminant (h^2 - a c, computed by the caller in the
// form that avoids cancellation). Returns the smallest root in (tMin, tMax), or tMax for none.
// Uses q = h + sign(h) sqrt(disc), roots c/q and q/a: no subtraction of nearly equal numbers.
real nearestQuadraticRoot(real a, real h, real c, real disc, real tMin, real tMax) {
  if (disc < R(0.0) || a <= R(0.0)) return tMax;
  real q = h + (h >= R(0.0) ? sqrt(disc) : -sqrt(disc));
  real t0 = q / a;
  real t1 = q != R(0.0) ? c / q : t0;
  real tNear = min(t0, t1);
  real tFar = max(t0, t1);
  if (tNear > tMin && tNear < tMax) return tNear;
  if (tFar > tMin && tFar < tMax) return tFar;
  return tMax;
}

#endif
