// Surface data at the closest hit, computed once: position, unit geometric normal, material.
#ifndef VKM_SURFACE_GLSL
#define VKM_SURFACE_GLSL
#include "trace.glsl"

struct Surface {
  vec3r position;
  vec3r normal;      // unit, world space, outward
  uint material;
  vec2 uv;           // texture coordinates (0 unless the scene has textures)
  float uvDensity;   // uv units per world unit at the point (mip selection)
};

// Kind and index in the kind's array of a primitive id: ids are sorted by kind, and the counts are
// specialization constants, so this is a few constant comparisons and no memory access.
uvec2 kindAndIndex(uint id) {
  uint base = 0u;
  if (id < base + kSphereCount) return uvec2(VKM_PRIM_SPHERE, id - base);
  base += kSphereCount;
  if (id < base + kPlaneCount) return uvec2(VKM_PRIM_PLANE, id - base);
  base += kPlaneCount;
  if (id < base + kBoxCount) return uvec2(VKM_PRIM_BOX, id - base);
  base += kBoxCount;
  if (id < base + kDiskCount) return uvec2(VKM_PRIM_DISK, id - base);
  base += kDiskCount;
  if (id < base + kCylinderCount) return uvec2(VKM_PRIM_CYLINDER, id - base);
  base += kCylinderCount;
  if (id < base + kConeCount) return uvec2(VKM_PRIM_CONE, id - base);
  base += kConeCount;
  return uvec2(VKM_PRIM_SDF, id - base);
}

// Outward normal of a primitive at a point given in the record's own space.
vec3r localNormal(uvec2 prim, vec3r p) {
  uint index = prim.y;
  switch (prim.x) {
#if VKM_HAS_SPHERE
    case VKM_PRIM_SPHERE: return sphereNormal(spheres[index], p);
#endif
#if VKM_HAS_PLANE
    case VKM_PRIM_PLANE: return planeNormal(planes[index]);
#endif
#if VKM_HAS_BOX
    case VKM_PRIM_BOX: return boxNormal(boxes[index], p);
#endif
#if VKM_HAS_DISK
    case VKM_PRIM_DISK: return diskNormal(disks[index]);
#endif
#if VKM_HAS_CYLINDER
    case VKM_PRIM_CYLINDER: return cylinderNormal(cylinders[index], p);
#endif
#if VKM_HAS_CONE
    case VKM_PRIM_CONE: return coneNormal(cones[index], p);
#endif
    default: return vec3r(0, 1, 0);
  }
}

#if VKM_HAS_TEXTURES
#include "uv.glsl"
#endif

Surface surfaceAt(Ray ray, Hit hit) {
  uvec2 prim = kindAndIndex(hit.primitive);
  Surface s;
  s.position = rayAt(ray, hit.t);
  s.material = hit.material;
  s.uv = vec2(0);
  s.uvDensity = 1.0;
#if VKM_HAS_SDF
  if (prim.x == VKM_PRIM_SDF) {
    // Central to the march's own threshold at this distance (the pixel footprint).
    s.normal = sdfNormal(prim.y, s.position, R(0.5) * sdfThreshold(hit.t * length(ray.direction)));
    return s;
  }
#endif
#if VKM_HAS_TRANSFORMS
  uint transform = primitives[hit.primitive].transform;
  if (transform != VKM_NO_TRANSFORM) {
    vec3r local = pointToObject(s.position, transform);
    vec3r localN = localNormal(prim, local);
    s.normal = normalize(normalToWorld(localN, transform));
#if VKM_HAS_TEXTURES
    s.uv = primitiveUV(prim, local, localN, s.uvDensity);  // textures stick to the object
#endif
    return s;
  }
#endif
  s.normal = normalize(localNormal(prim, s.position));
#if VKM_HAS_TEXTURES
  s.uv = primitiveUV(prim, s.position, s.normal, s.uvDensity);
#endif
  return s;
}

#endif
