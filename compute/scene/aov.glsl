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

vec3 gAovPosition = vec3(0), gAovNormal = vec3(0), gAovAlbedo = vec3(0);
float gAovDepth = 0.0;
uint gAovHits = 0u, gAovId = 0u;

// A sample's camera ray met `hit` (n: the shading normal facing the camera; mat: textured).
void recordPrimaryHit(Ray ray, Hit hit, Surface surf, vec3r n, Material mat) {
  gAovPosition += vec3(surf.position);
  gAovNormal += vec3(n);
  gAovDepth += float(hit.t * length(ray.direction));
  gAovAlbedo += vec3(mat.colorAmbient.rgb);
  if (gAovHits == 0u) gAovId = hit.primitive + 1u;
  ++gAovHits;
}
#endif
#endif
