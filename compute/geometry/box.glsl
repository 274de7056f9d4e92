#ifndef VKM_BOX_GLSL
#define VKM_BOX_GLSL

// Slab test. Axes the ray is parallel to are handled explicitly (no 0 * Inf = NaN): the ray misses
// unless its origin lies within that slab. A ray from inside returns the exit distance.
real intersectBox(Ray ray, Box box, real tMin, real tMax) {
  vec3r lo = vec3r(box.boxMin.xyz);
  vec3r hi = vec3r(box.boxMax.xyz);
  real tNear = -VKM_REAL_MAX;
  real tFar = VKM_REAL_MAX;
  for (int axis = 0; axis < 3; ++axis) {
    real o = ray.origin[axis];
    real d = ray.direction[axis];
    if (d == R(0.0)) {
      if (o < lo[axis] || o > hi[axis]) return tMax;
      continue;
    }
    real inv = R(1.0) / d;
    real t0 = (lo[axis] - o) * inv;
    real t1 = (hi[axis] - o) * inv;
    tNear = max(tNear, min(t0, t1));
    tFar = min(tFar, max(t0, t1));
  }
  if (tNear > tFar) return tMax;
  if (tNear > tMin && tNear < tMax) return tNear;
  if (tFar > tMin && tFar < tMax) return tFar;
  return tMax;
}

// The normal of the face the point lies on: the face nearest to it in world distance (no
// relative measure, so a box 1e-9 thick still has its top face on top).
vec3r boxNormal(Box box, vec3r p) {
  vec3r lo = vec3r(box.boxMin.xyz), hi = vec3r(box.boxMax.xyz);
  vec3r toLo = abs(p - lo), toHi = abs(hi - p);
  vec3r a = min(toLo, toHi);
  vec3r s = mix(vec3r(1), vec3r(-1), lessThan(toLo, toHi));
  if (a.x <= a.y && a.x <= a.z) return vec3r(s.x, 0, 0);
  if (a.y <= a.z) return vec3r(0, s.y, 0);
  return vec3r(0, 0, s.z);
}

real boxCurvature(Box box, vec3r p, vec3r n) { return R(0.0); }

// Per face, the two face coordinates mapped onto [0, 1].
vec2 boxUv(Box box, vec3 p, vec3 n, out float density) {
  vec3 lo = vec3(box.boxMin.xyz), hi = vec3(box.boxMax.xyz);
  vec3 q = (p - lo) / (hi - lo);
  density = 1.0 / min(hi.x - lo.x, min(hi.y - lo.y, hi.z - lo.z));
  vec3 a = abs(n);
  if (a.x >= a.y && a.x >= a.z) return q.zy;
  if (a.y >= a.z) return q.xz;
  return q.xy;
}

#endif
