// Pinhole camera: a point (u, v) on the image plane, in pixels from the top-left corner.
#ifndef VKM_CAMERA_GLSL
#define VKM_CAMERA_GLSL
#include "common/ray.glsl"
#include "common/random.glsl"

Ray cameraRay(vec2r pixelPoint) {
#if VKM_MULTI_VIEW
  // The image is a grid of views: find this pixel's view and its point within it.
  uvec2 size = uvec2(scene.viewWidth, scene.viewHeight);
  uvec2 cell = uvec2(floor(pixelPoint)) / size;
  View view = views[cell.y * scene.viewsX + cell.x];
  vec2r local = pixelPoint - vec2r(cell * size);
  vec2r ndc = vec2r(R(2.0) * local.x / real(size.x) - R(1.0), R(1.0) - R(2.0) * local.y / real(size.y));
  vec3r dir = vec3r(view.forward.xyz) + ndc.x * vec3r(view.right.xyz) + ndc.y * vec3r(view.up.xyz);
  return Ray(vec3r(view.origin.xyz), normalize(dir));
#else
  vec2r ndc = vec2r(R(2.0) * pixelPoint.x / real(scene.imageWidth) - R(1.0),
                    R(1.0) - R(2.0) * pixelPoint.y / real(scene.imageHeight));
  vec3r dir = vec3r(scene.cameraForward.xyz) + ndc.x * vec3r(scene.cameraRight.xyz) + ndc.y * vec3r(scene.cameraUp.xyz);
  return Ray(vec3r(scene.cameraOrigin.xyz), normalize(dir));
#endif
}

// Sobol's first two dimensions (van der Corput in base 2, and the sequence of the polynomial
// x + 1), as 32-bit fractions: every 2^k consecutive points from 0 put one point in each of
// the 2^k cells of any 2^a x 2^b grid with a + b = k.
uvec2 sobol2(uint i) {
  uint x = bitfieldReverse(i), y = 0u;
  for (uint v = 0x80000000u; i != 0u; i >>= 1u, v ^= v >> 1u)
    if ((i & 1u) != 0u) y ^= v;
  return uvec2(x, y);
}

// Position of sample s in its pixel (scene.samplePattern):
// - stratified: the centre for one sample per pixel, otherwise a jittered point in stratum s of a
//   strataX x (spp / strataX) grid (strataX divides spp, so every stratum gets exactly one sample
//   and the estimate is unbiased);
// - regular: the centre of stratum s (POV-Ray's regular supersampling; biased, no noise);
// - Sobol: point s of the sequence, XOR-scrambled by a hash of the pixel and seed (random digit
//   scrambling keeps the strata and makes each point uniform in the pixel: unbiased).
vec2r samplePosition(uvec2 pixel, uint s) {
  if (scene.samplePattern == VKM_SAMPLER_SOBOL) {
    uint h = pcgHash(pixel.x ^ pcgHash(pixel.y ^ pcgHash(scene.seed ^ 0x50b01u)));
    uvec2 bits = sobol2(s) ^ uvec2(h, pcgHash(h));
    return vec2r(pixel) + vec2r(vec2(bits >> 8u) * (1.0 / 16777216.0));
  }
  if (kSamplesPerPixel == 1u) return vec2r(pixel) + vec2r(0.5);
  uint strataY = kSamplesPerPixel / scene.strataX;
  vec2 jitter = scene.samplePattern == VKM_SAMPLER_REGULAR ? vec2(0.5) : random2(pixel, seededSample(s, scene.seed), 0u);
  vec2r cell = vec2r(real(s % scene.strataX), real(s / scene.strataX));
  return vec2r(pixel) + (cell + vec2r(jitter)) / vec2r(real(scene.strataX), real(strataY));
}

#endif
