// Procedural textures: a pattern t(u, v) in [0, 1] that drives the diffuse colour (mix of the
// material's colour and the texture colour), or scales k_s or k_t. Each pattern compiles only when used.
#ifndef VKM_TEXTURE_GLSL
#define VKM_TEXTURE_GLSL
#include "../common/random.glsl"

#if VKM_HAS_NOISE
// Gradient (Perlin) noise in 2-D, mapped to [0, 1].
vec2 gradientAt(ivec2 cell) {
  float angle = float(pcgHash(uint(cell.x) * 1597334677u ^ uint(cell.y) * 3812015801u)) * (6.2831853 / 4294967296.0);
  return vec2(cos(angle), sin(angle));
}
float gradientNoise(vec2 x) {
  ivec2 i = ivec2(floor(x));
  vec2 f = x - floor(x);
  vec2 w = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);  // quintic fade
  float a = dot(gradientAt(i), f), b = dot(gradientAt(i + ivec2(1, 0)), f - vec2(1, 0));
  float c = dot(gradientAt(i + ivec2(0, 1)), f - vec2(0, 1)), d = dot(gradientAt(i + ivec2(1, 1)), f - vec2(1, 1));
  return clamp(0.5 + 0.7071 * mix(mix(a, b, w.x), mix(c, d, w.x), w.y), 0.0, 1.0);
}
#endif

#if VKM_HAS_CHECKER
// The checker box-filtered over a square of side w (uv units) around uv: the integral of its
// triangle waves (Quilez), 1 where floor(u) + floor(v) is odd. Filtering by the ray's footprint
// keeps a checker receding to the horizon from aliasing into noise (and float from disagreeing
// with double there, where each sample's cell depends on the last bits of a hit 1e5 away); w has a
// floor of 1e-3 cells, where float still resolves the difference of the two waves.
float filteredChecker(vec2 uv, float w) {
  w = max(w, 1e-3);
  // A box inside one cell is that cell's value exactly (the integral's formula is good to ~1e-6).
  if (floor(uv - 0.5 * w) == floor(uv + 0.5 * w)) return float((int(floor(uv.x)) + int(floor(uv.y))) & 1);
  vec2 i = 2.0 * (abs(fract((uv - 0.5 * w) * 0.5) - 0.5) - abs(fract((uv + 0.5 * w) * 0.5) - 0.5)) / w;
  return clamp(0.5 - 0.5 * i.x * i.y, 0.0, 1.0);
}
#endif

// The pattern at uv; `width` is the filter width in the pattern's own units (the checker uses it).
float texturePattern(uint kind, vec2 uv, float width) {
#if VKM_HAS_CHECKER
  if (kind == VKM_TEXTURE_CHECKER) return filteredChecker(uv, width);
#endif
#if VKM_HAS_STRIPES
  if (kind == VKM_TEXTURE_STRIPES) return fract(uv.x) < 0.5 ? 0.0 : 1.0;
#endif
#if VKM_HAS_NOISE
  if (kind == VKM_TEXTURE_NOISE) return gradientNoise(uv);
#endif
  return 0.0;
}

// Applies a material's texture at uv to the material itself (the shading code reads it as usual).
// `footprint` is the width of the ray's cone at the point (world units) and `cosView` |N.V|:
// with trilinear filtering they pick the mip level (ray cones, Akenine-Moller et al. 2019).
void applyTexture(inout Material mat, vec2 uv, float uvDensity, float footprint, float cosView) {
  if (mat.texture == VKM_TEXTURE_NONE) return;
  vec4 s = vec4(mat.textureScale);
  vec2 st = uv * s.xy + s.zw;
#if VKM_IMAGE_TEXTURE_COUNT > 0
  if (mat.texture == VKM_TEXTURE_IMAGE) {
    float lod = 0.0;
    if (mat.trilinear != 0u) {
      float texels = float(textureSize(imageTextures[nonuniformEXT(mat.image)], 0).x) * max(s.x, s.y) * uvDensity;
      lod = log2(max(footprint * texels / max(cosView, 0.1), 1e-8));
    }
    vec4 texel = textureLod(imageTextures[nonuniformEXT(mat.image)], st, lod);
    real luminance = real(dot(texel.rgb, vec3(0.2126, 0.7152, 0.0722)));
    if (mat.textureTarget == VKM_TARGET_SPECULAR) mat.specularKs.w *= luminance;
    else if (mat.textureTarget == VKM_TARGET_TRANSPARENCY) mat.diffuseShine.w *= luminance;
    else mat.colorAmbient.rgb *= texel.rgb;
    return;
  }
#endif
  // The footprint in pattern units, stretched by the view's obliquity as the mip level is, and
  // shared among the pixel's samples (each stands for 1/sqrt(spp) of the pixel's width).
  float width = footprint * uvDensity * max(s.x, s.y) / (max(cosView, 0.1) * sqrt(float(max(scene.samplesPerPixel, 1u))));
  real t = real(texturePattern(mat.texture, st, width));
  if (mat.textureTarget == VKM_TARGET_SPECULAR) mat.specularKs.w *= t;
  else if (mat.textureTarget == VKM_TARGET_TRANSPARENCY) mat.diffuseShine.w *= t;
  else mat.colorAmbient.rgb = mix(mat.colorAmbient.rgb, mat.textureColor.rgb, t);
}

#endif
