#ifndef VKM_DISK_GLSL
#define VKM_DISK_GLSL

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

vec3r diskNormal(Disk disk) { return vec3r(disk.normal.xyz); }

#endif
