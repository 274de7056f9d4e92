// Ray queries over the scene's primitives: closest hit for camera rays, any hit for shadow rays.
// Primitives are sorted by kind, so each kind is one loop over its own array and a hit's
// primitive id is the kind's base plus the index in that array.
#ifndef VKM_TRACE_GLSL
#define VKM_TRACE_GLSL
#include "../common/ray.glsl"
#include "transform.glsl"
#include "../geometry/kinds.glsl"
#include "../sdf/march.glsl"
#include "../mesh/traverse.glsl"

// Per kind: `hitKind(i, base, ray, tMin, tMax)` intersects record i, moving the ray to object
// space first when that kind has transformed records (VKM_XFORM_KIND).
// A transformed record's ray starts near the object: at its closest approach to the record's
// anchor (a point of it, in object space) when that lies ahead. An object-space origin millions of
// object units away (a sphere scaled (1e-6, 1, 1e6)) would otherwise cost the intersection every
// digit its distance takes; t is measured from the original origin again afterwards.
#if VKM_HAS_TRANSFORMS
// One call of the kind's intersection for both (every call is inlined): an untransformed record's
// ray with t0 = 0 gives the same t as the plain call, exactly.
#define VKM_DEFINE_HIT(ID, Kind, kind, KIND, array, ANCHOR) \
  VKM_WHEN(VKM_HAS_##KIND)(real hit##Kind(uint i, uint base, Ray ray, real tMin, real tMax) { \
    real t0 = R(0.0); \
    if (VKM_XFORM_##KIND != 0 && primitives[base + i].transform != VKM_NO_TRANSFORM) { \
      ray = toObject(ray, primitives[base + i].transform); \
      t0 = max(dot(vec3r(array[i].ANCHOR.xyz) - ray.origin, ray.direction) / dot(ray.direction, ray.direction), R(0.0)); \
      ray.origin += t0 * ray.direction; \
    } \
    real t = intersect##Kind(ray, array[i], tMin - t0, tMax - t0); \
    return t >= tMax - t0 ? tMax : t + t0; \
  })
#else
#define VKM_DEFINE_HIT(ID, Kind, kind, KIND, array, ANCHOR) \
  VKM_WHEN(VKM_HAS_##KIND)(real hit##Kind(uint i, uint base, Ray ray, real tMin, real tMax) { \
    return intersect##Kind(ray, array[i], tMin, tMax); \
  })
#endif
VKM_ANALYTIC_KINDS(VKM_DEFINE_HIT)

// Whether record `id` is out of the way of a ray: a shadow ray of light `shadowOf` passes that
// light's shape, and every shadow ray passes a shape that casts no shadows (VKM_ANY_LIGHT).
#if VKM_HAS_LIGHT_SHAPES
#define VKM_PASSES(id, shadowOf) \
  (shadowOf != VKM_NOT_SHADOW_RAY && (primitives[id].shadowLight == shadowOf || primitives[id].shadowLight == VKM_ANY_LIGHT))
#else
#define VKM_PASSES(id, shadowOf) false
#endif

// Loops over one kind's records; `base` advances past the kind either way.
#define VKM_CLOSEST_LOOP(ID, Kind, kind, KIND, array, ANCHOR) \
  VKM_WHEN(VKM_HAS_##KIND)(for (uint i = 0u; i < VKM_KIND_COUNT(ID, Kind); ++i) { \
    if (VKM_PASSES(base + i, shadowOf)) continue; \
    real t = hit##Kind(i, base, ray, tMin, hit.t); \
    if (t < hit.t) { hit.t = t; hit.primitive = base + i; hit.material = primitives[base + i].material; } \
  }) \
  base += VKM_KIND_COUNT(ID, Kind);
#define VKM_ANY_LOOP(ID, Kind, kind, KIND, array, ANCHOR) \
  VKM_WHEN(VKM_HAS_##KIND)(for (uint i = 0u; i < VKM_KIND_COUNT(ID, Kind); ++i) { \
    if (VKM_PASSES(base + i, shadowOf)) continue; \
    if (hit##Kind(i, base, ray, tMin, tMax) < tMax) return true; \
  }) \
  base += VKM_KIND_COUNT(ID, Kind);

// `sdf` false leaves the SDF objects out (soft shadows march them on their own); `shadowOf`: the
// light a shadow ray is traced towards, or VKM_NOT_SHADOW_RAY.
Hit traceClosestOf(Ray ray, real tMin, real tMax, bool sdf, uint shadowOf) {
  Hit hit = VKM_MISS(tMax);
  uint base = 0u;
  VKM_ANALYTIC_KINDS(VKM_CLOSEST_LOOP)
#if VKM_HAS_SDF
  for (uint i = 0u; sdf && i < kSdfCount; ++i) {
    real t = marchSdf(i, ray, tMin, hit.t);
    if (t < hit.t) { hit.t = t; hit.primitive = base + i; hit.material = sdfObjects[i].material; }
  }
#endif
#if VKM_HAS_MESH && !VKM_MESH_PACKETS  // packets: the caller traces meshes (mesh/packet.glsl)
  traceMeshesOf(ray, tMin, /* anyHit= */ false, hit);
#endif
  return hit;
}
Hit traceClosest(Ray ray, real tMin, real tMax) { return traceClosestOf(ray, tMin, tMax, /* sdf= */ true, VKM_NOT_SHADOW_RAY); }

// True when anything lies on the open segment (tMin, tMax) of the ray (for a shadow ray of light
// `shadowOf`: anything but what that light's shadow rays pass).
bool traceAnyOf(Ray ray, real tMin, real tMax, bool sdf, uint shadowOf) {
  uint base = 0u;
  VKM_ANALYTIC_KINDS(VKM_ANY_LOOP)
#if VKM_HAS_SDF
  for (uint i = 0u; sdf && i < kSdfCount; ++i)
    if (marchSdf(i, ray, tMin, tMax) < tMax) return true;
#endif
#if VKM_HAS_MESH && !VKM_MESH_PACKETS
  Hit meshHit = VKM_MISS(tMax);
  if (traceMeshesOf(ray, tMin, /* anyHit= */ true, meshHit)) return true;
#endif
  return false;
}
bool traceAny(Ray ray, real tMin, real tMax) { return traceAnyOf(ray, tMin, tMax, /* sdf= */ true, VKM_NOT_SHADOW_RAY); }

#endif
