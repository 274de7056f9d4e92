// Hashing and gradient noise, one text for both languages: the shaders' random numbers and SDF
// displacement (GLSL, in the build's precision) and the engine's CPU twin of the SDF (C++, double,
// through engine/core/hash_noise.h), so the two cannot drift apart.
// Written in the subset GLSL and C++ (with GLM) share, against the aliases `uint`, `real`,
// `vec3r`, `ivec3`, `R()`, and VKM_SHARED_FN (`inline` in C++, nothing in GLSL).
// Perlin's improved noise (12 edge gradients, quintic fade) over an integer lattice hashed with
// one PCG round a point: |noise| <= 1 and |grad noise| < 3.5; the engine derives a displaced SDF
// object's step scale from that bound (engine/scene/sdf.h kNoiseLipschitz; tests/unit/sdf_test.cpp
// checks it).
#ifndef VKM_SHARED_HASH_NOISE_H
#define VKM_SHARED_HASH_NOISE_H

// One PCG round (O'Neill's RXS-M-XS output of one LCG step): a well-mixed 32-bit hash of v.
VKM_SHARED_FN uint pcgHash(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// One PCG round per lattice point.
VKM_SHARED_FN uint noiseHash(ivec3 c) {
  return pcgHash((uint(c.x) * 73856093u) ^ (uint(c.y) * 19349663u) ^ (uint(c.z) * 83492791u));
}

// Perlin's improved-noise gradient of hash h (the 12 cube-edge directions, 4 of them twice).
VKM_SHARED_FN real noiseGradient(uint h, vec3r d) {
  h &= 15u;
  real u = h < 8u ? d.x : d.y;
  real v = h < 4u ? d.y : (h == 12u || h == 14u ? d.x : d.z);
  return ((h & 1u) == 0u ? u : -u) + ((h & 2u) == 0u ? v : -v);
}

VKM_SHARED_FN real gradientNoise(vec3r p) {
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
