// Deterministic per-pixel, per-sample random numbers (PCG hash); no state between dispatches.
#ifndef VKM_RANDOM_GLSL
#define VKM_RANDOM_GLSL

uint pcgHash(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// Two uniform numbers in [0, 1) for (pixel, sample, dimension pair).
vec2 random2(uvec2 pixel, uint sampleIndex, uint dimension) {
  uint h = pcgHash(pixel.x ^ pcgHash(pixel.y ^ pcgHash(sampleIndex ^ pcgHash(dimension))));
  uint h2 = pcgHash(h);
  return vec2(float(h >> 8u), float(h2 >> 8u)) * (1.0 / 16777216.0);
}

#endif
