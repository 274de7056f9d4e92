// Auxiliary outputs (VKM_AOVS builds; `--aov`, `--alpha`): what each sample's camera ray first
// meets, summed over the pixel's samples that hit something. Three vec4 a pixel in the AOV buffer:
//   [0] xyz position (relative to the render origin; the engine adds the origin), w hits
//   [1] xyz shading normal (world space, facing the camera), w distance along the camera ray
//   [2] rgb base colour C at the hit (textures applied), w the primitive id + 1 of the pixel's
//       first sample that hit (0: none), as uint bits
// The engine divides the sums by the hits and the hits by the samples (alpha).
#ifndef VKM_AOV_GLSL
#define VKM_AOV_GLSL
#if VKM_AOVS
#include "surface.glsl"

// One pixel's sums over the samples an invocation traces.
struct AovSum {
  vec3 position, normal, albedo;
  float depth;
  uint hits, id;
};

const AovSum kNoAovs = AovSum(vec3(0), vec3(0), vec3(0), 0.0, 0u, 0u);

// A sample's camera ray met `hit` (n: the shading normal facing the camera; mat: textured).
void addPrimaryHit(inout AovSum a, Ray ray, Hit hit, Surface surf, vec3r n, Material mat) {
  a.position += vec3(surf.position);
  a.normal += vec3(n);
  a.depth += float(hit.t * length(ray.direction));
  a.albedo += vec3(mat.colorAmbient.rgb);
  if (a.hits == 0u) a.id = hit.primitive + 1u;
  ++a.hits;
}

// render.comp's invocation traces one pixel: its sums, for the hit sites deep in the tracer.
AovSum gAov = kNoAovs;

void recordPrimaryHit(Ray ray, Hit hit, Surface surf, vec3r n, Material mat) {
  addPrimaryHit(gAov, ray, hit, surf, n, mat);
}
#endif
#endif
