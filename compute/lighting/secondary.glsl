// Whitted-style secondary rays without recursion: a bounded explicit stack of pending rays, each
// with the weight it carries to the pixel. A hit adds weight * local term, then pushes
//   reflection   weight * k_r * F   (F = 1 without a Fresnel mode; tinted for conductors)
//   transmission weight * k_t * (1 - F), refracted by Snell's law; total internal reflection
//                turns it into reflection.
// Rays deeper than max_depth or lighter than min_contribution are not traced. Media: each ray
// carries the stack of transparent objects it is inside (up to three nested, air outside); Snell's
// law and the dielectric Fresnel term use the ratio of the indices on both sides, and absorption
// (Beer-Lambert) that of the innermost medium.
// Texture footprints follow ray cones (Akenine-Moller et al. 2019) as a paraxial bundle: a signed
// width w and spread angle g, w += g t along a ray; a mirror of curvature k (positive where convex
// to the ray) gives g + 2 k w, a refraction into relative index eta (g - (eta - 1) k w) / eta. So a
// checker seen in a curved mirror or through a glass ball is filtered by the footprint it really
// has there, not by the camera's.
#ifndef VKM_SECONDARY_GLSL
#define VKM_SECONDARY_GLSL
#include "classic.glsl"
#include "../scene/aov.glsl"

#define VKM_NO_MEDIUM 0xffffffffu

struct PendingRay {
  Ray ray;
  vec3r weight;
  real width;    // the ray cone's signed width at the ray's origin (texture footprints)
  real spread;   // and its spread angle (radians; negative: converging)
  uint depth;
  uvec4 media;   // xyz: materials of the nested media, innermost last; w: how many (0: air)
};

uint innermost(uvec4 media) { return media.w == 0u ? VKM_NO_MEDIUM : media[media.w - 1u]; }
real mediumIor(uint medium) { return medium == VKM_NO_MEDIUM ? R(1.0) : real(materials[medium].optics.x); }

// The media after crossing a boundary of `material`: entering pushes it, leaving pops.
uvec4 crossBoundary(uvec4 media, uint material, bool entering) {
  if (!entering) {
    if (media.w > 0u) --media.w;
  } else if (media.w < 3u) {
    media[media.w] = material;
    ++media.w;
  } else {
    media.z = material;  // deeper nesting than tracked: the innermost is replaced
  }
  return media;
}

#if VKM_HAS_ABSORPTION
vec3r beerLambert(vec3r sigma, real distance) {
  // exp(-sigma d) through exp2, which both precisions have.
  vec3r x = -sigma * distance * R(1.4426950408889634);
  return vec3r(exp2r(x.x), exp2r(x.y), exp2r(x.z));
}
#endif

#if VKM_HAS_REFLECTION || VKM_HAS_TRANSPARENCY
// The rays a hit spawns, each with the weight it carries: bit 0 of the result, `transmitted`
// (refracted by Snell's law, or turned into reflection by total internal reflection); bit 1,
// `reflected`. Rays lighter than min_contribution are not spawned.
uint secondaryRays(PendingRay pr, Hit hit, Surface surf, Material mat, vec3r n, vec3r viewDir, bool entering,
                   real width, out PendingRay transmitted, out PendingRay reflected) {
  real minContribution = real(scene.quality.x);
  real kr = real(mat.diffuseShine.z), kt = real(mat.diffuseShine.w);
  // n_transmitted / n_incident: into this material from the current medium, or out of it into the
  // medium around it.
  uvec4 beyond = crossBoundary(pr.media, surf.material, entering);
  real nIncident = entering ? mediumIor(innermost(pr.media)) : real(mat.optics.x);
  real eta = mediumIor(innermost(beyond)) / nIncident;
  real cosI = dot(n, viewDir);
  vec3r fresnel = mat.fresnel == VKM_FRESNEL_NONE ? vec3r(1) : fresnelOf(mat, cosI, eta);
  vec3r reflectWeight = pr.weight * kr * fresnel;
  vec3r transmitWeight = pr.weight * kt * (mat.fresnel == VKM_FRESNEL_NONE ? vec3r(1) : vec3r(1) - fresnel);
  vec3r d = -viewDir;
  // The surface's curvature as the ray meets it (convex: positive), only where a ray is spawned.
  real curvature = R(0.0);
  if (max(maxComponent(reflectWeight), maxComponent(transmitWeight)) > minContribution) {
    curvature = surfaceCurvature(hit, surf);
    if (!entering) curvature = -curvature;
  }
  uint spawned = 0u;
#if VKM_HAS_TRANSPARENCY
  if (maxComponent(transmitWeight) > minContribution) {
    vec3r refracted = refract(d, n, R(1.0) / eta);
    if (refracted == vec3r(0)) {
      reflectWeight += transmitWeight;  // total internal reflection
    } else {
      real spread = (pr.spread - (eta - R(1.0)) * curvature * width) / eta;
      transmitted = PendingRay(Ray(spawnOrigin(surf, -n), refracted), transmitWeight, width, spread, pr.depth + 1u, beyond);
      spawned |= 1u;
    }
  }
#endif
  if (maxComponent(reflectWeight) > minContribution) {
    reflected = PendingRay(Ray(spawnOrigin(surf, n), reflect(d, n)), reflectWeight, width,
                           pr.spread + R(2.0) * curvature * width, pr.depth + 1u, pr.media);
    spawned |= 2u;
  }
  return spawned;
}

vec3r traceRadiance(Ray cameraRay, inout uint rays) {
  PendingRay stack[VKM_RAY_STACK_SIZE];
  int top = 0;
  stack[top++] = PendingRay(cameraRay, vec3r(1), R(0.0), real(scene.quality.y), 0u, uvec4(0));
  vec3r radiance = vec3r(0);
  while (top > 0) {
    PendingRay pr = stack[--top];
    Hit hit = traceClosest(pr.ray, R(0.0), VKM_REAL_MAX);
    if (pr.depth > 0u) ++rays;
    if (hit.primitive == VKM_NO_HIT) {
#if VKM_TRANSPARENT_BACKGROUND
      if (pr.depth == 0u) continue;  // alpha 0 there: the background is left to the compositor
#endif
      radiance += pr.weight * vec3r(scene.background.rgb);
      continue;
    }
#if VKM_HAS_ABSORPTION
    uint medium = innermost(pr.media);
    if (medium != VKM_NO_MEDIUM)
      pr.weight *= beerLambert(vec3r(materials[medium].absorption.rgb), hit.t * length(pr.ray.direction));
#endif
    Surface surf = surfaceAt(pr.ray, hit);
    vec3r viewDir = -normalize(pr.ray.direction);
    real width = pr.width + pr.spread * hit.t * length(pr.ray.direction);
    Material mat = surfaceMaterial(surf, abs(width), abs(dot(surf.normal, viewDir)));
    bool entering = dot(surf.normal, viewDir) >= R(0.0);
    vec3r n = entering ? surf.normal : -surf.normal;
#if VKM_AOVS
    if (pr.depth == 0u) recordPrimaryHit(pr.ray, hit, surf, n, mat);
#endif
    radiance += pr.weight * shadeClassic(pr.ray, hit, surf, mat, n, viewDir, rays);
    if (pr.depth >= kMaxDepth) continue;

    PendingRay transmitted, reflected;
    uint spawned = secondaryRays(pr, hit, surf, mat, n, viewDir, entering, width, transmitted, reflected);
    // Transmission first, as the bounded stack has room: reflection is dropped before it.
    if ((spawned & 1u) != 0u && top < VKM_RAY_STACK_SIZE) stack[top++] = transmitted;
    if ((spawned & 2u) != 0u && top < VKM_RAY_STACK_SIZE) stack[top++] = reflected;
  }
  return radiance;
}
#endif

#endif
