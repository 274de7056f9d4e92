// The classic illumination model at one surface point:
//   I = C k_a I_a + sum_l f_att,l vis_l I_l (C k_d max(N.L, 0) + S k_s max(R.V, 0)^n)
// with C the diffuse colour, S the specular colour, R the mirror direction of L about N. A light
// contributes only where N.L > 0 (a light behind the surface lights neither term).
#ifndef VKM_CLASSIC_GLSL
#define VKM_CLASSIC_GLSL
#include "../scene/surface.glsl"
#include "lights.glsl"

// Distance to push a secondary ray's origin off the surface: a few ulps of the largest magnitude
// that went into computing the point, so it works at tiny and huge scene scales alike.
real originOffset(Ray ray, real t, vec3r p) {
  real magnitude = max(maxComponent(abs(p)), max(maxComponent(abs(ray.origin)), t * length(ray.direction)));
  return VKM_REAL_EPSILON * magnitude;
}

// Adds the shadow rays it traces to `rays`.
vec3r shadeClassic(Ray ray, Hit hit, inout uint rays) {
  Surface surf = surfaceAt(ray, hit);
  Material mat = materials[surf.material];
  vec3r viewDir = -normalize(ray.direction);
  // Two-sided: shade the side the ray arrived from (planes, disks, a camera inside a sphere).
  vec3r n = dot(surf.normal, viewDir) < R(0.0) ? -surf.normal : surf.normal;
  vec3r color = vec3r(mat.colorAmbient.rgb);
  vec3r specularColor = vec3r(mat.specularKs.rgb);
  real ka = real(mat.colorAmbient.w), ks = real(mat.specularKs.w);
  real kd = real(mat.diffuseShine.x), shininess = real(mat.diffuseShine.y);

  vec3r result = color * ka * vec3r(scene.ambient.rgb);
  vec3r shadowOrigin = surf.position + originOffset(ray, hit.t, surf.position) * n;

  for (uint l = 0u; l < kLightCount; ++l) {
    Light light = lights[l];
    LightSample ls = sampleLight(light, surf.position, n);
    real nDotL = dot(n, ls.toLight);
    if (nDotL <= R(0.0)) continue;
#if VKM_HAS_SHADOWS
    if ((light.flags & VKM_LIGHT_CASTS_SHADOWS) != 0u) {
      ++rays;
      // The segment ends at the light; a distant light's segment is unbounded.
      real tMax = ls.distance == VKM_REAL_MAX ? VKM_REAL_MAX : length(vec3r(light.position.xyz) - shadowOrigin);
      if (traceAny(Ray(shadowOrigin, ls.toLight), R(0.0), tMax)) continue;
    }
#endif
    vec3r reflected = R(2.0) * nDotL * n - ls.toLight;
    real rDotV = dot(reflected, viewDir);
    vec3r term = color * (kd * nDotL);
    if (rDotV > R(0.0) && ks > R(0.0)) term += specularColor * (ks * powr(min(rDotV, R(1.0)), shininess));
    result += ls.radiance * term;
  }
  return result;
}

#endif
