#ifndef VKM_RAY_GLSL
#define VKM_RAY_GLSL

// A ray o + t d. `direction` need not be unit length: object-space rays keep the world t.
struct Ray {
  vec3r origin;
  vec3r direction;
};

// Closest-hit query result: parametric distance, the primitive hit (VKM_NO_HIT for none) and its
// material. The material is picked up in the traversal loop, where the primitive index is uniform
// across the subgroup, so shading needs no divergent load of the primitive table.
struct Hit {
  real t;
  uint primitive;
  uint material;
#if VKM_HAS_MESH
  uint triangle;       // mesh hits: the triangle's id (MeshTriangleInfo[])
  vec2r barycentric;   // mesh hits: weights of the triangle's second and third vertices
#endif
};

#if VKM_HAS_MESH
#define VKM_MISS(tMax) Hit(tMax, VKM_NO_HIT, 0u, 0u, vec2r(0))
#else
#define VKM_MISS(tMax) Hit(tMax, VKM_NO_HIT, 0u)
#endif

vec3r rayAt(Ray ray, real t) { return ray.origin + t * ray.direction; }

#endif
