// 3-D gradient noise for SDF displacement: Perlin's improved noise (12 edge gradients, quintic
// fade) over an integer lattice hashed with one PCG round a point. |noise| <= 1 and |grad noise| < 3.5; the engine
// derives the displaced object's step scale from that bound (engine/scene/sdf.h kNoiseLipschitz),
// and its CPU twin (noise3 in engine/scene/sdf.cpp) checks these numbers.
#ifndef VKM_SDF_NOISE_GLSL
#define VKM_SDF_NOISE_GLSL
#include "../common/random.glsl"

// Perlin's improved-noise gradient of hash h (the 12 cube-edge directions, 4 of them twice).
real noiseGradient(uint h, vec3r d) {
  h &= 15u;
  real u = h < 8u ? d.x : d.y;
  real v = h < 4u ? d.y : (h == 12u || h == 14u ? d.x : d.z);
  return ((h & 1u) == 0u ? u : -u) + ((h & 2u) == 0u ? v : -v);
}

// One PCG round per lattice point.
uint noiseHash(ivec3 c) { return pcgHash((uint(c.x) * 73856093u) ^ (uint(c.y) * 19349663u) ^ (uint(c.z) * 83492791u)); }

real sdfNoise(vec3r p) {
  vec3r cell = floor(p);
  ivec3 i = ivec3(cell);
  vec3r f = p - cell;
  vec3r u = f * f * f * (f * (f * R(6.0) - R(15.0)) + R(10.0));
  real n[8];
  for (int k = 0; k < 8; ++k) {
    ivec3 o = ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    n[k] = noiseGradient(noiseHash(i + o), f - vec3r(o));
  }
  return mix(mix(mix(n[0], n[1], u.x), mix(n[2], n[3], u.x), u.y), mix(mix(n[4], n[5], u.x), mix(n[6], n[7], u.x), u.y),
             u.z);
}

#endif
