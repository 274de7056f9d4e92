// The render pass: one invocation a pixel of the current tile, samples [sampleBegin, sampleEnd).
// The accumulator keeps the running sum of samples; the engine divides by the sample count.
#version 460
#extension GL_GOOGLE_include_directive : require
#if VKM_IMAGE_TEXTURE_COUNT > 0
#extension GL_EXT_nonuniform_qualifier : require
#endif

#include "scene/bindings.glsl"
#include "common/random.glsl"
#include "camera.glsl"
#include "lighting/secondary.glsl"

layout(local_size_x = VKM_WORKGROUP_X, local_size_y = VKM_WORKGROUP_Y) in;
layout(std430, set = 0, binding = VKM_BINDING_COUNTERS) buffer CounterBuffer { uint counters[]; };
layout(push_constant) uniform PushBlock { DispatchParams params; };
#include "common/tile_blocks.glsl"
// The accumulator is a storage buffer, not an image: lavapipe stores to a linear buffer several
// times faster.
#include "common/outputs.glsl"

// Radiance of one camera sample; counts the rays it traced.
vec3r traceSample(uvec2 pixel, uint s, inout uint rays, inout uint nonFinite, inout uint clamped) {
  gSampleSeed = pcgHash(pixel.x ^ pcgHash(pixel.y ^ pcgHash(seededSample(s, scene.seed))));
  Ray ray = cameraRay(samplePosition(pixel, s));
  ++rays;
#if VKM_HAS_REFLECTION || VKM_HAS_TRANSPARENCY
  vec3r radiance = traceRadiance(ray, rays);
#else
  // Primary rays only: no stack to keep.
  Hit hit = traceClosest(ray, R(0.0), VKM_REAL_MAX);
#if VKM_TRANSPARENT_BACKGROUND
  vec3r radiance = vec3r(0);  // alpha 0 there: the background is left to the compositor
#else
  vec3r radiance = vec3r(scene.background.rgb);
#endif
  if (hit.primitive != VKM_NO_HIT) {
    Surface surf;
    vec3r viewDir, n;
    Material mat;
    cameraHitShading(ray, hit, surf, viewDir, n, mat);
#if VKM_AOVS
    recordPrimaryHit(ray, hit, surf, n, mat);
#endif
    radiance = shadeClassic(ray, hit, surf, mat, n, viewDir, rays);
  }
#endif
  if (any(isnan(radiance)) || any(isinf(radiance))) radiance = storableRadiance(radiance, nonFinite, clamped);
  return radiance;
}

void main() {
  uvec2 block;
  bool inTile = tileBlock(params, block);
  uvec2 local = block + gl_LocalInvocationID.xy;
  if (!inTile || local.x >= params.tileWidth || local.y >= params.tileHeight) return;
  uvec2 pixel = uvec2(params.tileX, params.tileY) + local;
#if VKM_REFINE_LIST
  // Adaptive antialiasing: the grid enumerates the pixels the contrast test picked.
  uint slot = pixel.y * VKM_REFINE_ROW + pixel.x;
  if (slot >= refineCount) return;
  pixel = uvec2(refinePixels[slot] & 0xffffu, refinePixels[slot] >> 16u);
#endif
  uint index = pixel.y * scene.imageWidth + pixel.x;
#if VKM_MULTI_VIEW
  // Grid cells past the views of this frame stay black and trace nothing.
  uvec2 cell = pixel / uvec2(scene.viewWidth, scene.viewHeight);
  if (cell.y * scene.viewsX + cell.x >= uint(views[0].origin.w)) {
    accumulator[index] = vec4(0);
    return;
  }
#endif
  uint rays = 0u, nonFinite = 0u, clamped = 0u;
  vec3r sum = vec3r(0);
  // One call site (traceSample is inlined where it is called, and llvmpipe's JIT time grows with
  // the code). On CPU devices a dispatch traces one sample, with no sample loop: llvmpipe runs a
  // loop's body with per-lane masks, 40 % slower on spheres.json.
#if VKM_ONE_SAMPLE_PASS
  sum = traceSample(pixel, params.sampleBegin, rays, nonFinite, clamped);
#else
  for (uint s = params.sampleBegin; s < params.sampleEnd; ++s) sum += traceSample(pixel, s, rays, nonFinite, clamped);
#endif
  vec4 previous = params.firstPass != 0u ? vec4(0) : accumulator[index];
  accumulator[index] = storableSum(previous + vec4(vec3(sum), float(rays)), clamped);
#if VKM_SDF_STATS
  uvec4 counted = params.firstPass != 0u ? uvec4(0) : sdfStats[index];
  sdfStats[index] = uvec4(counted.x + gSdfSteps, counted.y + gSdfMarches, counted.z + gSdfLimitHits,
                          max(counted.w, gSdfMaxSteps));
#endif
#if VKM_AOVS
  writeAovs(index, params.firstPass != 0u, gAov);
#endif
  if (nonFinite != 0u) atomicAdd(counters[params.counterSlot * VKM_COUNTER_COUNT + VKM_COUNTER_NONFINITE], nonFinite);
  if (clamped != 0u) atomicAdd(counters[params.counterSlot * VKM_COUNTER_COUNT + VKM_COUNTER_CLAMPED], clamped);
#if VKM_HAS_SDF
  if (gSdfOvershoots != 0u)
    atomicAdd(counters[params.counterSlot * VKM_COUNTER_COUNT + VKM_COUNTER_SDF_OVERSHOOTS], gSdfOvershoots);
#endif
}
