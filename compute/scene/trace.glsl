// Ray queries over the scene's primitives: closest hit for camera rays, any hit for shadow rays.
// Primitives are sorted by kind, so each kind is one loop over its own array and a hit's
// primitive id is the kind's base plus the index in that array.
#ifndef VKM_TRACE_GLSL
#define VKM_TRACE_GLSL
#include "../common/ray.glsl"
#include "transform.glsl"
#include "../geometry/sphere.glsl"
#include "../geometry/plane.glsl"
#include "../geometry/box.glsl"
#include "../geometry/disk.glsl"
#include "../geometry/cylinder.glsl"
#include "../geometry/cone.glsl"
#include "../sdf/march.glsl"
#include "../mesh/traverse.glsl"

// Per kind: `hitKIND(i, base, ray, tMin, tMax)` intersects record i, moving the ray to object
// space first when that kind has transformed records (VKM_XFORM_KIND).
// A transformed record's ray starts near the object: at its closest approach to `anchor` (a
// point of the record, in object space) when that lies ahead. An object-space origin millions of
// object units away (a sphere scaled (1e-6, 1, 1e6)) would otherwise cost the intersection every
// digit its distance takes; t is measured from the original origin again afterwards.
#if VKM_HAS_TRANSFORMS
#define VKM_DEFINE_HIT(NAME, INTERSECT, SHIFTED, ARRAY, XFORM) \
  real NAME(uint i, uint base, Ray ray, real tMin, real tMax) { \
    if (XFORM != 0 && primitives[base + i].transform != VKM_NO_TRANSFORM) { \
      Ray local = toObject(ray, primitives[base + i].transform); \
      real t0 = max(dot(vec3r(ARRAY[i].ANCHOR_OF_##ARRAY.xyz) - local.origin, local.direction) / \
                    dot(local.direction, local.direction), R(0.0)); \
      local.origin += t0 * local.direction; \
      real t = SHIFTED(local, ARRAY[i], tMin - t0, tMax - t0); \
      return t >= tMax - t0 ? tMax : t + t0; \
    } \
    return INTERSECT(ray, ARRAY[i], tMin, tMax); \
  }
#define ANCHOR_OF_spheres centerRadius
#define ANCHOR_OF_boxes boxMin
#define ANCHOR_OF_disks centerRadius
#define ANCHOR_OF_cylinders baseRadius
#define ANCHOR_OF_cones baseRadius
#define ANCHOR_OF_planes normalOffset
#else
#define VKM_DEFINE_HIT(NAME, INTERSECT, SHIFTED, ARRAY, XFORM) \
  real NAME(uint i, uint base, Ray ray, real tMin, real tMax) { return INTERSECT(ray, ARRAY[i], tMin, tMax); }
#endif

#if VKM_HAS_SPHERE
VKM_DEFINE_HIT(hitSphere, intersectSphere, intersectSphereAround, spheres, VKM_XFORM_SPHERE)
#endif
#if VKM_HAS_PLANE
VKM_DEFINE_HIT(hitPlane, intersectPlane, intersectPlane, planes, 0)
#endif
#if VKM_HAS_BOX
VKM_DEFINE_HIT(hitBox, intersectBox, intersectBox, boxes, VKM_XFORM_BOX)
#endif
#if VKM_HAS_DISK
VKM_DEFINE_HIT(hitDisk, intersectDisk, intersectDisk, disks, VKM_XFORM_DISK)
#endif
#if VKM_HAS_CYLINDER
VKM_DEFINE_HIT(hitCylinder, intersectCylinder, intersectCylinder, cylinders, VKM_XFORM_CYLINDER)
#endif
#if VKM_HAS_CONE
VKM_DEFINE_HIT(hitCone, intersectCone, intersectCone, cones, VKM_XFORM_CONE)
#endif

// Whether record `id` is out of the way of a ray: a shadow ray of light `shadowOf` passes that
// light's shape, and every shadow ray passes a shape that casts no shadows (VKM_ANY_LIGHT).
#if VKM_HAS_LIGHT_SHAPES
#define VKM_PASSES(id, shadowOf) \
  (shadowOf != VKM_NOT_SHADOW_RAY && (primitives[id].shadowLight == shadowOf || primitives[id].shadowLight == VKM_ANY_LIGHT))
#else
#define VKM_PASSES(id, shadowOf) false
#endif

// Loops over one kind's records; `base` advances past the kind either way.
#define VKM_CLOSEST_LOOP(HIT, COUNT) \
  for (uint i = 0u; i < COUNT; ++i) { \
    if (VKM_PASSES(base + i, shadowOf)) continue; \
    real t = HIT(i, base, ray, tMin, hit.t); \
    if (t < hit.t) { hit.t = t; hit.primitive = base + i; hit.material = primitives[base + i].material; } \
  }
#define VKM_ANY_LOOP(HIT, COUNT) \
  for (uint i = 0u; i < COUNT; ++i) { \
    if (VKM_PASSES(base + i, shadowOf)) continue; \
    if (HIT(i, base, ray, tMin, tMax) < tMax) return true; \
  }

// `sdf` false leaves the SDF objects out (soft shadows march them on their own); `shadowOf`: the
// light a shadow ray is traced towards, or VKM_NOT_SHADOW_RAY.
Hit traceClosestOf(Ray ray, real tMin, real tMax, bool sdf, uint shadowOf) {
  Hit hit = VKM_MISS(tMax);
  uint base = 0u;
#if VKM_HAS_SPHERE
  VKM_CLOSEST_LOOP(hitSphere, kSphereCount)
#endif
  base += kSphereCount;
#if VKM_HAS_PLANE
  VKM_CLOSEST_LOOP(hitPlane, kPlaneCount)
#endif
  base += kPlaneCount;
#if VKM_HAS_BOX
  VKM_CLOSEST_LOOP(hitBox, kBoxCount)
#endif
  base += kBoxCount;
#if VKM_HAS_DISK
  VKM_CLOSEST_LOOP(hitDisk, kDiskCount)
#endif
  base += kDiskCount;
#if VKM_HAS_CYLINDER
  VKM_CLOSEST_LOOP(hitCylinder, kCylinderCount)
#endif
  base += kCylinderCount;
#if VKM_HAS_CONE
  VKM_CLOSEST_LOOP(hitCone, kConeCount)
#endif
#if VKM_HAS_SDF
  base += kConeCount;
  for (uint i = 0u; sdf && i < kSdfCount; ++i) {
    real t = marchSdf(i, ray, tMin, hit.t);
    if (t < hit.t) { hit.t = t; hit.primitive = base + i; hit.material = sdfObjects[i].material; }
  }
#endif
#if VKM_HAS_MESH && !VKM_MESH_PACKETS  // packets: the caller traces meshes (mesh/packet.glsl)
  traceMeshesOf(ray, tMin, false, hit);
#endif
  return hit;
}
Hit traceClosest(Ray ray, real tMin, real tMax) { return traceClosestOf(ray, tMin, tMax, true, VKM_NOT_SHADOW_RAY); }

// True when anything lies on the open segment (tMin, tMax) of the ray (for a shadow ray of light
// `shadowOf`: anything but what that light's shadow rays pass).
bool traceAnyOf(Ray ray, real tMin, real tMax, bool sdf, uint shadowOf) {
  uint base = 0u;
#if VKM_HAS_SPHERE
  VKM_ANY_LOOP(hitSphere, kSphereCount)
#endif
  base += kSphereCount;
#if VKM_HAS_PLANE
  VKM_ANY_LOOP(hitPlane, kPlaneCount)
#endif
  base += kPlaneCount;
#if VKM_HAS_BOX
  VKM_ANY_LOOP(hitBox, kBoxCount)
#endif
  base += kBoxCount;
#if VKM_HAS_DISK
  VKM_ANY_LOOP(hitDisk, kDiskCount)
#endif
  base += kDiskCount;
#if VKM_HAS_CYLINDER
  VKM_ANY_LOOP(hitCylinder, kCylinderCount)
#endif
  base += kCylinderCount;
#if VKM_HAS_CONE
  VKM_ANY_LOOP(hitCone, kConeCount)
#endif
#if VKM_HAS_SDF
  for (uint i = 0u; sdf && i < kSdfCount; ++i)
    if (marchSdf(i, ray, tMin, tMax) < tMax) return true;
#endif
#if VKM_HAS_MESH && !VKM_MESH_PACKETS
  Hit meshHit = VKM_MISS(tMax);
  if (traceMeshesOf(ray, tMin, true, meshHit)) return true;
#endif
  return false;
}
bool traceAny(Ray ray, real tMin, real tMax) { return traceAnyOf(ray, tMin, tMax, true, VKM_NOT_SHADOW_RAY); }

#endif
