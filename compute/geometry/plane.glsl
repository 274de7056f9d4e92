#ifndef VKM_PLANE_GLSL
#define VKM_PLANE_GLSL

real intersectPlane(Ray ray, Plane plane, real tMin, real tMax) {
  vec3r n = vec3r(plane.normalOffset.xyz);
  real denom = dot(n, ray.direction);
  if (denom == R(0.0)) return tMax;    // parallel: no hit, even for a ray inside the plane
  real t = (real(plane.normalOffset.w) - dot(n, ray.origin)) / denom;
  return (t > tMin && t < tMax) ? t : tMax;
}

vec3r planeNormal(Plane plane) { return vec3r(plane.normalOffset.xyz); }

#endif
