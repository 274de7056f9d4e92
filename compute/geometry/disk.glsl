#ifndef VKM_DISK_GLSL
#define VKM_DISK_GLSL
#include "tangent_frame.glsl"

real intersectDisk(Ray ray, Disk disk, real tMin, real tMax) {
  vec3r n = vec3r(disk.normal.xyz);
  vec3r c = vec3r(disk.centerRadius.xyz);
  real denom = dot(n, ray.direction);
  if (denom == R(0.0)) return tMax;
  real t = dot(n, c - ray.origin) / denom;
  if (!(t > tMin && t < tMax)) return tMax;
  vec3r offset = rayAt(ray, t) - c;
  real radius = real(disk.centerRadius.w);
  return dot(offset, offset) <= radius * radius ? t : tMax;
}

vec3r diskNormal(Disk disk, vec3r p) { return vec3r(disk.normal.xyz); }

real diskCurvature(Disk disk, vec3r p, vec3r n) { return R(0.0); }

// The disk mapped onto [0, 1]^2.
vec2 diskUv(Disk disk, vec3 p, vec3 n, out float density) {
  vec4 c = vec4(disk.centerRadius);
  vec3 t1, t2;
  tangentFrame(vec3(disk.normal.xyz), t1, t2);
  density = 1.0 / (2.0 * c.w);
  return vec2(dot(p - c.xyz, t1), dot(p - c.xyz, t2)) / (2.0 * c.w) + 0.5;
}

#endif
