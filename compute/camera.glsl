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

// Position of sample s in its pixel: the centre for one sample per pixel, otherwise a jittered
// point in stratum s of a strataX x (spp / strataX) grid (strataX divides spp, so every stratum
// gets exactly one sample and the estimate is unbiased).
vec2r samplePosition(uvec2 pixel, uint s) {
  if (kSamplesPerPixel == 1u) return vec2r(pixel) + vec2r(0.5);
  uint strataY = kSamplesPerPixel / scene.strataX;
  vec2 jitter = random2(pixel, seededSample(s, scene.seed), 0u);
  vec2r cell = vec2r(real(s % scene.strataX), real(s / scene.strataX));
  return vec2r(pixel) + (cell + vec2r(jitter)) / vec2r(real(scene.strataX), real(strataY));
}

#endif
