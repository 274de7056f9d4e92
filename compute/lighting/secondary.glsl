// Whitted-style secondary rays without recursion: a bounded explicit stack of pending rays, each
// with the weight it carries to the pixel. A hit adds weight * local term, then pushes
//   reflection   weight * k_r * F   (F = 1 without a Fresnel mode; tinted for conductors)
//   transmission weight * k_t * (1 - F), refracted by Snell's law; total internal reflection
//                turns it into reflection.
// Rays deeper than max_depth or lighter than min_contribution are not traced. Media: a ray that
// enters a transparent object travels in its material (Beer-Lambert absorption) until it leaves.
#ifndef VKM_SECONDARY_GLSL
#define VKM_SECONDARY_GLSL
#include "classic.glsl"

#define VKM_NO_MEDIUM 0xffffffffu

struct PendingRay {
  Ray ray;
  vec3r weight;
  real distance; // travelled from the camera to the ray's origin (texture footprints)
  uint depth;
  uint medium;   // material the ray travels in, or VKM_NO_MEDIUM for the surrounding air
};

#if VKM_HAS_ABSORPTION
vec3r beerLambert(vec3r sigma, real distance) {
  // exp(-sigma d) through exp2, which both precisions have.
  vec3r x = -sigma * distance * R(1.4426950408889634);
  return vec3r(exp2r(x.x), exp2r(x.y), exp2r(x.z));
}
#endif

vec3r traceRadiance(Ray cameraRay, inout uint rays) {
  PendingRay stack[VKM_RAY_STACK_SIZE];
  int top = 0;
  stack[top++] = PendingRay(cameraRay, vec3r(1), R(0.0), 0u, VKM_NO_MEDIUM);
  vec3r radiance = vec3r(0);
  real minContribution = real(scene.quality.x);
  while (top > 0) {
    PendingRay pr = stack[--top];
    Hit hit = traceClosest(pr.ray, R(0.0), VKM_REAL_MAX);
    if (pr.depth > 0u) ++rays;
    if (hit.primitive == VKM_NO_HIT) {
      radiance += pr.weight * vec3r(scene.background.rgb);
      continue;
    }
#if VKM_HAS_ABSORPTION
    if (pr.medium != VKM_NO_MEDIUM)
      pr.weight *= beerLambert(vec3r(materials[pr.medium].absorption.rgb), hit.t * length(pr.ray.direction));
#endif
    Surface surf = surfaceAt(pr.ray, hit);
    vec3r viewDir = -normalize(pr.ray.direction);
    real travelled = pr.distance + hit.t * length(pr.ray.direction);
    Material mat = surfaceMaterial(surf, travelled * real(scene.quality.y), abs(dot(surf.normal, viewDir)));
    bool entering = dot(surf.normal, viewDir) >= R(0.0);
    vec3r n = entering ? surf.normal : -surf.normal;
    radiance += pr.weight * shadeClassic(pr.ray, hit, surf, mat, n, viewDir, rays);
    if (pr.depth >= kMaxDepth) continue;

    real kr = real(mat.diffuseShine.z), kt = real(mat.diffuseShine.w);
    real ior = real(mat.optics.x);
    real eta = entering ? ior : R(1.0) / ior;  // n_transmitted / n_incident
    real cosI = dot(n, viewDir);
    vec3r fresnel = mat.fresnel == VKM_FRESNEL_NONE ? vec3r(1) : fresnelOf(mat, cosI, eta);
    vec3r reflectWeight = pr.weight * kr * fresnel;
    vec3r transmitWeight = pr.weight * kt * (mat.fresnel == VKM_FRESNEL_NONE ? vec3r(1) : vec3r(1) - fresnel);
    real offset = originOffset(pr.ray, hit.t, surf.position);
    vec3r d = -viewDir;
#if VKM_HAS_TRANSPARENCY
    if (maxComponent(transmitWeight) > minContribution) {
      vec3r refracted = refract(d, n, R(1.0) / eta);
      if (refracted == vec3r(0)) {
        reflectWeight += transmitWeight;  // total internal reflection
      } else if (top < VKM_RAY_STACK_SIZE) {
        stack[top++] = PendingRay(Ray(surf.position - offset * n, refracted), transmitWeight, travelled, pr.depth + 1u,
                                  entering ? surf.material : VKM_NO_MEDIUM);
      }
    }
#endif
    if (maxComponent(reflectWeight) > minContribution && top < VKM_RAY_STACK_SIZE)
      stack[top++] = PendingRay(Ray(surf.position + offset * n, reflect(d, n)), reflectWeight, travelled, pr.depth + 1u,
                                pr.medium);
  }
  return radiance;
}

#endif
