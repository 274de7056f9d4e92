// The analytic primitive kinds: one table that the GLSL dispatch (bindings, tracing, normals,
// curvature, texture coordinates) and the C++ tables (the PrimitiveKind enum, names, counts,
// bindings, specialization ids, shader defines) are generated from. Shared by both languages,
// as constants.h is; CONTRIBUTING.md says how to add a kind.
//
// One entry a kind, in id order (primitives are sorted by kind: each kind's ids are one range):
//   X(ID, Kind, kind, KIND, array, ANCHOR)
//   ID      its number: 0, 1, ... in table order (VKM_PRIM_KIND, PrimitiveKind::Kind)
//   Kind    its record struct in structs.h
//   kind    the prefix of its functions in geometry/kind.glsl, all in the record's own space:
//             real  intersectKind(Ray ray, Kind rec, real tMin, real tMax)   tMax where none;
//                   tMin < 0 for a transformed record's ray, started at its closest approach to
//                   ANCHOR, whose roots may lie behind its origin
//             vec3r kindNormal(Kind rec, vec3r p)                 outward, unit
//             real  kindCurvature(Kind rec, vec3r p, vec3r n)     mean curvature (ray cones)
//             vec2  kindUv(Kind rec, vec3 p, vec3 n, out float density)   texture coordinates
//                   and uv units per unit length there
//           and its JSON "type" (scene_loader.cpp parses it)
//   KIND    the suffix of its defines: VKM_HAS_KIND, VKM_XFORM_KIND (ShaderPlan::defines)
//   array   its GLSL array of records, bound at VKM_BINDING_FIRST_KIND + ID
//   ANCHOR  a field of its record whose xyz is a point of it: a transformed ray starts near it
#ifndef VKM_SHARED_PRIMITIVE_KINDS_H
#define VKM_SHARED_PRIMITIVE_KINDS_H

#define VKM_ANALYTIC_KINDS(X)                                \
  X(0, Sphere, sphere, SPHERE, spheres, centerRadius)        \
  X(1, Plane, plane, PLANE, planes, normalOffset)            \
  X(2, Box, box, BOX, boxes, boxMin)                         \
  X(3, Disk, disk, DISK, disks, centerRadius)                \
  X(4, Cylinder, cylinder, CYLINDER, cylinders, baseRadius)  \
  X(5, Cone, cone, CONE, cones, baseRadius)                  \
  X(6, Capsule, capsule, CAPSULE, capsules, baseRadius)

// How many there are: (0 + 1 + 1 ...), an integer constant expression in both languages. The
// scene header has room for 8 (SceneHeader::kindCount0..7).
#define VKM_COUNT_ONE_(ID, Kind, kind, KIND, array, ANCHOR) +1
#define VKM_PRIM_KIND_COUNT (0 VKM_ANALYTIC_KINDS(VKM_COUNT_ONE_))
#define VKM_PRIM_SDF  VKM_PRIM_KIND_COUNT        // signed-distance objects come after the kinds
#define VKM_PRIM_MESH (VKM_PRIM_KIND_COUNT + 1)  // mesh instances after the SDF objects

// VKM_WHEN(FLAG)(code): the code where FLAG expands to 1, nothing where it expands to 0, for
// generated code that depends on a kind's VKM_HAS_KIND (a macro cannot expand to an #if). The code
// is one macro argument: no comma outside parentheses.
#define VKM_CAT_(a, b) a##b
#define VKM_CAT(a, b) VKM_CAT_(a, b)
#define VKM_WHEN_1(code) code
#define VKM_WHEN_0(code)
#define VKM_WHEN(flag) VKM_CAT(VKM_WHEN_, flag)

#endif
