// The classic illumination model at one surface point:
//   I = E + C k_a I_a + sum_l f_att,l vis_l I_l (C k_d max(N.L, 0) + S W(theta) lobe^n)
// with E the surface's emission (0 but for emissive materials and lights' shapes; it lights
// nothing else), C the diffuse colour, S the specular colour, lobe = max(R.V, 0) (Phong, R the
// mirror direction of L about N) or max(N.H, 0) (Blinn), and W(theta) = k_s or k_s F(theta) at the
// light's incidence theta (fresnel.glsl). A light contributes only where N.L > 0. vis is 0 or 1 for opaque
// occluders; transparent occluders pass k_t of the light at each crossing.
#ifndef VKM_CLASSIC_GLSL
#define VKM_CLASSIC_GLSL
#include "../scene/surface.glsl"
#include "fresnel.glsl"
#include "lights.glsl"
#include "texture.glsl"
#include "../common/random.glsl"

// The material at a surface point, its texture applied; `footprint` (world units) and `cosView`
// choose the mip level of trilinear image textures.
Material surfaceMaterial(Surface surf, real footprint, real cosView) {
  Material mat = materials[surf.material];
#if VKM_HAS_TEXTURES
  applyTexture(mat, surf.uv, surf.uvDensity, float(footprint), float(cosView));
#endif
  return mat;
}

// What reaches a surface point of everything light `light` sends along the shadow segment
// (0, tMax); `sdf` false leaves the SDF objects to the soft shadows.
vec3r shadowTransmittance(Ray ray, real tMax, bool sdf, uint light, inout uint rays) {
  ++rays;
#if VKM_HAS_TRANSPARENCY
  // Cross transparent occluders one by one, multiplying by their k_t; an opaque one ends it.
  vec3r transmitted = vec3r(1);
  for (uint crossing = 0u; crossing < 16u; ++crossing) {
    Hit hit = traceClosestOf(ray, R(0.0), tMax, sdf, light);
    if (hit.primitive == VKM_NO_HIT) return transmitted;
#if VKM_HAS_TEXTURED_TRANSPARENCY
    // k_t is textured: the occluder's surface and texture (a second copy of both in the shader,
    // which only such scenes pay for in JIT time).
    real kt = real(surfaceMaterial(surfaceAt(ray, hit), R(0.0), R(1.0)).diffuseShine.w);
#else
    real kt = real(materials[hit.material].diffuseShine.w);
#endif
    if (kt <= R(0.0)) return vec3r(0);
    transmitted *= kt;
    vec3r p = rayAt(ray, hit.t);
    real step = hit.t + R(2.0) * hitError(ray, hit.t, p);  // along the ray, past the crossing
    ray.origin = rayAt(ray, step);
    tMax = tMax == VKM_REAL_MAX ? tMax : tMax - step;
    if (tMax <= R(0.0)) return transmitted;
    ++rays;
  }
  return vec3r(0);
#else
  return traceAnyOf(ray, R(0.0), tMax, sdf, light) ? vec3r(0) : vec3r(1);
#endif
}

// A camera ray's hit as the classic model shades it: the surface, the direction to the viewer,
// the normal on the viewer's side (two-sided: planes, disks, a camera inside a sphere), and the
// material with its texture (mip level from the hit's footprint).
void cameraHitShading(Ray ray, Hit hit, out Surface surf, out vec3r viewDir, out vec3r n, out Material mat) {
  surf = surfaceAt(ray, hit);
  viewDir = -normalize(ray.direction);
  n = dot(surf.normal, viewDir) < R(0.0) ? -surf.normal : surf.normal;
  mat = surfaceMaterial(surf, hit.t * real(scene.quality.y), dot(n, viewDir));
}

// What a hit gives before any light: the ambient term C k_a I_a, plus the emission E where the
// surface emits towards the viewer (`n` faces the viewer; a one-sided emitter glows on the side
// whose normal is optics.yzw).
vec3r unlitTerm(Material mat, vec3r n) {
  vec3r term = vec3r(mat.colorAmbient.rgb) * real(mat.colorAmbient.w) * vec3r(scene.ambient.rgb);
#if VKM_HAS_EMISSION
  vec3r side = vec3r(mat.optics.yzw);
  if (side == vec3r(0) || dot(n, side) > R(0.5)) term += vec3r(mat.emission.rgb);
#endif
  return term;
}

// Where a hit's shadow rays start: off the surface along `n`, the normal facing the viewer.
vec3r shadowRayOrigin(Ray ray, Hit hit, Surface surf, vec3r n) {
  return spawnOrigin(surf, n);
}

// The shadow segment from `origin`: it ends at the light; a distant light's is unbounded.
real shadowSegment(LightSample ls, vec3r origin) {
  return ls.distance == VKM_REAL_MAX ? VKM_REAL_MAX : length(ls.position - origin);
}

// Per camera sample: picks the Warn grid points a sample shadow-tests when it may not test all.
uint gSampleSeed = 0u;

// Diffuse and specular response to a unit light sample with N.L = nDotL > 0 (unshadowed).
vec3r lightTerm(LightSample ls, Material mat, vec3r n, vec3r viewDir, real nDotL) {
  real ks = real(mat.specularKs.w), kd = real(mat.diffuseShine.x), shininess = real(mat.diffuseShine.y);
  vec3r term = vec3r(mat.colorAmbient.rgb) * (kd * nDotL);
  if (ks > R(0.0)) {
    real lobe;
#if VKM_HAS_BLINN
    if ((mat.flags & VKM_MATERIAL_BLINN) != 0u)
      lobe = dot(n, normalize(ls.toLight + viewDir));
    else
#endif
      lobe = dot(R(2.0) * nDotL * n - ls.toLight, viewDir);
    if (lobe > R(0.0)) term += vec3r(mat.specularKs.rgb) * specularW(mat, nDotL) * powr(min(lobe, R(1.0)), shininess);
  }
  return term;
}

// Whether a light sample lights the surface and is worth its shadow ray: it faces the surface
// and its radiance (max rgb) exceeds the light cut-off (quality.light_cutoff, 0 by default: only
// black samples are skipped). Raising the cut-off is light culling, a speed/accuracy knob.
bool lightSampleCounts(LightSample ls, real nDotL) {
  return nDotL > R(0.0) && maxComponent(ls.radiance) > real(scene.cutoffs.y);
}

// One light sample's diffuse and specular contribution, shadowed (`l`: the light's index).
vec3r lightContribution(Light light, uint l, LightSample ls, Material mat, vec3r n, vec3r viewDir, vec3r shadowOrigin,
                        inout uint rays) {
  real nDotL = dot(n, ls.toLight);
  if (!lightSampleCounts(ls, nDotL)) return vec3r(0);
  vec3r radiance = ls.radiance;
#if VKM_HAS_SHADOWS
  if ((light.flags & VKM_LIGHT_CASTS_SHADOWS) != 0u) {
    real tMax = shadowSegment(ls, shadowOrigin);
    Ray shadowRay = Ray(shadowOrigin, ls.toLight);
#if VKM_HAS_SOFT_SHADOWS
    // Soft shadows: SDF objects darken by how closely the shadow ray passes them (opaque).
    real penumbra = real(light.position.w);
    radiance *= shadowTransmittance(shadowRay, tMax, penumbra <= R(0.0), l, rays);
    for (uint i = 0u; penumbra > R(0.0) && i < kSdfCount && radiance != vec3r(0); ++i)
      radiance *= sdfSoftVisibility(i, shadowRay, R(0.0), tMax, penumbra);
#else
    radiance *= shadowTransmittance(shadowRay, tMax, /* sdf= */ true, l, rays);
#endif
    if (radiance == vec3r(0)) return vec3r(0);
  }
#endif
  return radiance * lightTerm(ls, mat, n, viewDir, nDotL);
}

// The local (direct) term at a hit. `n` faces the viewer; adds the shadow rays it traces to `rays`.
vec3r shadeClassic(Ray ray, Hit hit, Surface surf, Material mat, vec3r n, vec3r viewDir, inout uint rays) {
  vec3r result = unlitTerm(mat, n);
  vec3r shadowOrigin = shadowRayOrigin(ray, hit, surf, n);

  for (uint l = 0u; l < kLightCount; ++l) {
    Light light = lights[l];
#if VKM_HAS_WARN_LIGHT
    // Every grid point is a light of its own, with its own shadow ray: soft shadows. With a
    // sample budget K < N points, the grid is cut into K strata of consecutive points and one
    // point of each, chosen per camera sample, stands for its stratum (weight = stratum size):
    // unbiased, and the full grid again as samples accumulate. One call site of
    // lightContribution (and so of the shadow-ray code) for every light kind: the driver inlines
    // each call, and llvmpipe's JIT time grows with the code (whitted.json: 10.9 -> 3.9 s).
    bool warn = light.kind == VKM_LIGHT_WARN;
    uint points = light.gridX * light.gridY, budget = uint(light.cone.z);
    bool wholeGrid = budget == 0u || budget >= points;
    uint count = warn ? (wholeGrid ? points : budget) : 1u;
    uint gridI = 0u, gridJ = 0u;  // the whole grid row by row, without a division a point
    for (uint k = 0u; k < count; ++k) {
      LightSample ls;
      real weight = R(1.0);
      if (warn) {
        uint i = gridI, j = gridJ;
        if (!wholeGrid) {
          uint first = k * points / budget, size = (k + 1u) * points / budget - first;
          uint pick = first + pcgHash(gSampleSeed ^ (k * 2654435761u) ^ (l * 40503u)) % size;
          i = pick % light.gridX;
          j = pick / light.gridX;
          weight = real(size);
        }
        ls = sampleWarnPoint(light, i, j, surf.position, n);
        if (++gridI == light.gridX) {
          gridI = 0u;
          ++gridJ;
        }
      } else {
        ls = sampleLight(light, surf.position, n);
      }
      result += weight * lightContribution(light, l, ls, mat, n, viewDir, shadowOrigin, rays);
    }
#else
    // No Warn light: one sample a light, no inner loop.
    result += lightContribution(light, l, sampleLight(light, surf.position, n), mat, n, viewDir, shadowOrigin, rays);
#endif
  }
  return result;
}

// A non-finite sample (render.comp tests isnan/isinf first, on every sample): NaN (a defect) is
// written as 0, radiance past float's range (lights of 3e38 summed) becomes float's largest
// value; both are counted. Never a silent 0 for an overflow.
vec3r storableRadiance(vec3r radiance, inout uint nonFinite, inout uint clamped) {
  if (any(isnan(radiance))) {
    ++nonFinite;
    return vec3r(0);
  }
  ++clamped;
  return min(radiance, vec3r(R(3.402823466e38)));
}

// A pixel's running sum as float holds it: a sum past float's range (finite double samples, or
// float ones adding up) stays at float's largest value, counted.
vec4 storableSum(vec4 total, inout uint clamped) {
  if (any(isinf(total.rgb))) {
    ++clamped;
    total.rgb = min(total.rgb, vec3(3.402823466e38));
  }
  return total;
}

#endif
