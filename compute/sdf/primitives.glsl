// Signed distances of the SDF primitives, in their own frames (after Inigo Quilez's formulas).
// Exact unless noted; each is 1-Lipschitz. The scene's generated code (generated/scene.glsl)
// combines them per object.
#ifndef VKM_SDF_PRIMITIVES_GLSL
#define VKM_SDF_PRIMITIVES_GLSL
#include "../common/random.glsl"  // gradientNoise, for displace

real sdSphere(vec3r p, real r) { return length(p) - r; }

real sdBox(vec3r p, vec3r halfSize) {
  vec3r q = abs(p) - halfSize;
  return length(max(q, vec3r(0))) + min(maxComponent(q), R(0.0));
}

real sdRoundBox(vec3r p, vec3r halfSize, real r) { return sdBox(p, halfSize - vec3r(r)) - r; }

// Torus in the xz plane: major radius R, tube radius r.
real sdTorus(vec3r p, real major, real minor) {
  vec2r q = vec2r(length(p.xz) - major, p.y);
  return length(q) - minor;
}

real sdCapsule(vec3r p, vec3r a, vec3r b, real r) {
  vec3r pa = p - a, ba = b - a;
  real h = clamp(dot(pa, ba) / dot(ba, ba), R(0.0), R(1.0));
  return length(pa - ba * h) - r;
}

// Capped cylinder along y, centred: radius r, total height h.
real sdCylinder(vec3r p, real r, real h) {
  vec2r d = abs(vec2r(length(p.xz), p.y)) - vec2r(r, R(0.5) * h);
  return min(max(d.x, d.y), R(0.0)) + length(max(d, vec2r(0)));
}

// Capped cone along y, centred: base radius r at y = -h/2, apex at y = +h/2 (exact).
real sdCone(vec3r p, real r, real h) {
  vec2r q = vec2r(length(p.xz), p.y);
  vec2r k1 = vec2r(R(0.0), R(0.5) * h);
  vec2r k2 = vec2r(-r, h);
  vec2r ca = vec2r(q.x - min(q.x, q.y < R(0.0) ? r : R(0.0)), abs(q.y) - R(0.5) * h);
  vec2r cb = q - k1 + k2 * clamp(dot(k1 - q, k2) / dot(k2, k2), R(0.0), R(1.0));
  real s = (cb.x < R(0.0) && ca.y < R(0.0)) ? R(-1.0) : R(1.0);
  return s * sqrt(min(dot(ca, ca), dot(cb, cb)));
}

// Ellipsoid with semi-axes `radii`: a bound, (|p / radii| - 1) min(radii). p -> p / radii shrinks
// distances by at most 1 / min(radii), so this never overestimates the true distance and is
// 1-Lipschitz (the tighter k0 (k0 - 1) / k1 approximation is neither, inside the ellipsoid).
real sdEllipsoid(vec3r p, vec3r radii) { return (length(p / radii) - R(1.0)) * minComponent(radii); }

real sdPlane(vec3r p, vec3r n, real offset) { return dot(p, n) - offset; }

// Hexagonal prism along y, centred: circumradius-like size r (apothem), total height h.
real sdHexPrism(vec3r p, real r, real h) {
  const vec3r k = vec3r(R(-0.8660254037844386), R(0.5), R(0.5773502691896258));
  vec3r q = abs(p);
  vec2r xz = q.xz;
  xz -= R(2.0) * min(dot(k.xy, xz), R(0.0)) * k.xy;
  vec2r d = vec2r(length(xz - vec2r(clamp(xz.x, -k.z * r, k.z * r), r)) * sign(xz.y - r), q.y - R(0.5) * h);
  return min(max(d.x, d.y), R(0.0)) + length(max(d, vec2r(0)));
}

// Operations; the smooth ones blend over radius k (polynomial smooth minimum).
real opUnion(real a, real b) { return min(a, b); }
real opIntersection(real a, real b) { return max(a, b); }
real opSubtraction(real a, real b) { return max(a, -b); }
real opSmoothUnion(real a, real b, real k) {
  real h = max(k - abs(a - b), R(0.0)) / k;
  return min(a, b) - h * h * k * R(0.25);
}
real opSmoothIntersection(real a, real b, real k) { return -opSmoothUnion(-a, -b, k); }
real opSmoothSubtraction(real a, real b, real k) { return -opSmoothUnion(-a, b, k); }

// Domain deformations: rotate about y by rate * y (twist) or about z by rate * x (bend). Neither
// keeps distances: the engine scales the march's steps by 1 / |J| inside the object's bound.
vec3r opTwist(vec3r p, real rate) {
  vec2r cs = cossinr(rate * p.y);
  return vec3r(cs.x * p.x - cs.y * p.z, p.y, cs.y * p.x + cs.x * p.z);
}
vec3r opBend(vec3r p, real rate) {
  vec2r cs = cossinr(rate * p.x);
  return vec3r(cs.x * p.x - cs.y * p.y, cs.y * p.x + cs.x * p.y, p.z);
}

#endif
