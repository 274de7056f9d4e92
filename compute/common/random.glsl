// Deterministic per-pixel, per-sample random numbers (PCG hash); no state between dispatches.
#ifndef VKM_RANDOM_GLSL
#define VKM_RANDOM_GLSL
#include "precision.glsl"

#define VKM_SHARED_FN
#include "../shared/hash_noise.h"  // pcgHash, and the gradient noise of SDF displacement
#undef VKM_SHARED_FN

// The sample index a seed turns sample s into: seed 0 keeps the historical sequence; any other
// seed moves every sample to an unrelated hash input, so renders with different seeds share no
// sample positions (a reference must not reuse the tested render's samples).
uint seededSample(uint s, uint seed) { return seed == 0u ? s : s ^ pcgHash(seed * 2654435761u + 0x68e31da4u); }

// Two uniform numbers in [0, 1) for (pixel, sample, dimension pair); `sampleIndex` is seeded.
vec2 random2(uvec2 pixel, uint sampleIndex, uint dimension) {
  uint h = pcgHash(pixel.x ^ pcgHash(pixel.y ^ pcgHash(sampleIndex ^ pcgHash(dimension))));
  uint h2 = pcgHash(h);
  return vec2(float(h >> 8u), float(h2 >> 8u)) * (1.0 / 16777216.0);
}

#endif
