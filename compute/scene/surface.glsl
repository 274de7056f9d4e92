// Surface data at the closest hit, computed once: position, unit geometric normal, material.
#ifndef VKM_SURFACE_GLSL
#define VKM_SURFACE_GLSL
#include "trace.glsl"

struct Surface {
  vec3r position;
  vec3r normal;      // unit, world space, outward
  uint material;
};

// Outward normal of a primitive at a point given in the record's own space.
vec3r localNormal(Primitive prim, vec3r p) {
  switch (prim.kind) {
#if VKM_HAS_SPHERE
    case VKM_PRIM_SPHERE: return sphereNormal(spheres[prim.index], p);
#endif
#if VKM_HAS_PLANE
    case VKM_PRIM_PLANE: return planeNormal(planes[prim.index]);
#endif
#if VKM_HAS_BOX
    case VKM_PRIM_BOX: return boxNormal(boxes[prim.index], p);
#endif
#if VKM_HAS_DISK
    case VKM_PRIM_DISK: return diskNormal(disks[prim.index]);
#endif
#if VKM_HAS_CYLINDER
    case VKM_PRIM_CYLINDER: return cylinderNormal(cylinders[prim.index], p);
#endif
#if VKM_HAS_CONE
    case VKM_PRIM_CONE: return coneNormal(cones[prim.index], p);
#endif
    default: return vec3r(0, 1, 0);
  }
}

Surface surfaceAt(Ray ray, Hit hit) {
  Primitive prim = primitives[hit.primitive];
  Surface s;
  s.position = rayAt(ray, hit.t);
  s.material = prim.material;
#if VKM_HAS_TRANSFORMS
  if (prim.transform != VKM_NO_TRANSFORM) {
    vec3r local = pointToObject(s.position, prim.transform);
    s.normal = normalize(normalToWorld(localNormal(prim, local), prim.transform));
    return s;
  }
#endif
  s.normal = normalize(localNormal(prim, s.position));
  return s;
}

#endif
