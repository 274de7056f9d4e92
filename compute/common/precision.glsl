// Precision alias: every shader computes in `real`. VKM_DOUBLE=1 builds the double-precision
// reference (needs shaderFloat64), otherwise float. GLSL has no double transcendental functions,
// so the few the shaders need live here in both precisions.
#ifndef VKM_PRECISION_GLSL
#define VKM_PRECISION_GLSL

#define f32x4 vec4  // float storage in either precision (mesh data)

#if VKM_DOUBLE
#extension GL_ARB_gpu_shader_fp64 : require
#define real double
#define vec2r dvec2
#define vec3r dvec3
#define vec4r dvec4
#define real4 dvec4
// Literals: R(x) for exactly representable values only (0, 0.5, 1, 2, ...); glslang cannot paste
// an LF suffix, and a float literal converted to double keeps only float precision.
#define R(x) double(x)
// A relative tolerance for degenerate cases (a quadratic that is nearly linear, a vanishing
// denominator).
#define VKM_REAL_EPSILON R(1e-13)
// Relative error bound of a hit point o + t d on a record in world space: 16 unit roundoffs
// (surface.glsl's hitError); hits through a transform or a mesh instance take 4 times that.
#define VKM_HIT_ERROR R(1.7763568394002505e-15)
// Unit roundoff u = 2^-53: |fl(x) - x| <= u |x|. Error bounds are multiples of it (pbrt's gamma(n)).
#define VKM_REAL_ROUNDOFF R(1.1102230246251565e-16)
#define VKM_REAL_MAX R(1.7976931348623157e308)
#else
#define real float
#define vec2r vec2
#define vec3r vec3
#define vec4r vec4
#define real4 vec4
#define R(x) x
#define VKM_REAL_EPSILON R(2e-5)
#define VKM_HIT_ERROR R(9.536743e-7)
#define VKM_REAL_ROUNDOFF R(5.9604645e-8)
#define VKM_REAL_MAX R(3.402823466e38)
#endif

#if VKM_DOUBLE
// log2 for double: x = m * 2^e with m in [sqrt(1/2), sqrt(2)), log(m) = 2 atanh((m-1)/(m+1)).
double log2r(double x) {
  int e;
  double m = frexp(x, e);
  if (m < 0.70710678118654752LF) { m *= 2.0LF; e -= 1; }
  double s = (m - 1.0LF) / (m + 1.0LF);
  double s2 = s * s;
  double term = s, sum = 0.0LF;
  for (int k = 1; k <= 27; k += 2) { sum += term / double(k); term *= s2; }
  return double(e) + 2.0LF * sum * 1.4426950408889634074LF;
}
// exp2 for double: 2^y = 2^n * e^(f ln 2) with n = round(y), |f| <= 1/2.
double exp2r(double y) {
  if (y > 1024.0LF) return VKM_REAL_MAX * 2.0LF;  // +Inf
  if (y < -1075.0LF) return 0.0LF;
  double n = floor(y + 0.5LF);
  double x = (y - n) * 0.69314718055994530942LF;
  double term = 1.0LF, sum = 1.0LF;
  for (int k = 1; k <= 18; ++k) { term *= x / double(k); sum += term; }
  return ldexp(sum, int(n));
}
// (cos a, sin a) for double (GLSL's cos and sin are float only): a reduced to [-pi, pi], the
// series at a / 8, then three double-angle steps.
dvec2 cossinr(double a) {
  const double twoPi = 6.283185307179586477LF;
  double x = (a - twoPi * floor(a / twoPi + 0.5LF)) * 0.125LF;
  double x2 = x * x, s = x, c = 1.0LF, term = x;
  for (int k = 1; k <= 8; ++k) {
    term *= -x2 / double((2 * k) * (2 * k + 1));
    s += term;
  }
  term = 1.0LF;
  for (int k = 1; k <= 8; ++k) {
    term *= -x2 / double((2 * k - 1) * (2 * k));
    c += term;
  }
  for (int k = 0; k < 3; ++k) {
    double s2 = 2.0LF * s * c;
    c = (c - s) * (c + s);
    s = s2;
  }
  return dvec2(c, s);
}
#else
float log2r(float x) { return log2(x); }
float exp2r(float y) { return exp2(y); }
vec2 cossinr(float a) { return vec2(cos(a), sin(a)); }
#endif

// x^n for x >= 0 (n >= 0): stable for huge n (the result underflows to 0 cleanly) and x = 0.
real powr(real x, real n) {
  if (x <= R(0.0)) return n == R(0.0) ? R(1.0) : R(0.0);
  return exp2r(n * log2r(x));
}

real maxComponent(vec3r v) { return max(v.x, max(v.y, v.z)); }
real minComponent(vec3r v) { return min(v.x, min(v.y, v.z)); }

// min and max as selects, for hot loops over finite values: llvmpipe turns min()/max() into
// minps plus a NaN fix-up (three instructions), a select `a < b ? a : b` into one minps. They
// differ from min()/max() only when an argument is NaN.
real lessOf(real a, real b) { return a < b ? a : b; }
real greaterOf(real a, real b) { return a > b ? a : b; }
vec3r lessOf(vec3r a, vec3r b) { return mix(b, a, lessThan(a, b)); }
vec3r greaterOf(vec3r a, vec3r b) { return mix(b, a, greaterThan(a, b)); }
vec4r lessOf(vec4r a, vec4r b) { return mix(b, a, lessThan(a, b)); }
vec4r greaterOf(vec4r a, vec4r b) { return mix(b, a, greaterThan(a, b)); }

#endif
