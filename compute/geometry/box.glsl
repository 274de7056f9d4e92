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

// The normal of the face the point lies on: the axis where p is relatively closest to a face.
vec3r boxNormal(Box box, vec3r p) {
  vec3r center = R(0.5) * vec3r(box.boxMax.xyz + box.boxMin.xyz);
  vec3r halfSize = R(0.5) * vec3r(box.boxMax.xyz - box.boxMin.xyz);
  vec3r q = (p - center) / max(halfSize, vec3r(VKM_REAL_EPSILON * maxComponent(halfSize)));
  vec3r a = abs(q);
  if (a.x >= a.y && a.x >= a.z) return vec3r(sign(q.x), 0, 0);
  if (a.y >= a.z) return vec3r(0, sign(q.y), 0);
  return vec3r(0, 0, sign(q.z));
}

#endif
