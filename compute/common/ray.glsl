#ifndef VKM_RAY_GLSL
#define VKM_RAY_GLSL

// A ray o + t d. `direction` need not be unit length: object-space rays keep the world t.
struct Ray {
  vec3r origin;
  vec3r direction;
};

// Closest-hit query result: parametric distance and the primitive hit (VKM_NO_HIT for none).
struct Hit {
  real t;
  uint primitive;
};

vec3r rayAt(Ray ray, real t) { return ray.origin + t * ray.direction; }

#endif
