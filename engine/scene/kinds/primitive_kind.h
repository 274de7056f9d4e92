#pragma once
// What each analytic kind's C++ file (scene/kinds/KIND.cpp) defines, for every Kind of the kinds
// table (shared/primitive_kinds.h). With its GLSL file and its record in structs.h these are the
// whole kind: the loader, the placement, the scene bounds, the float-range check and the GPU packer
// reach it through the table.
#include <glm/glm.hpp>

#include <optional>
#include <string>

#include "scene/json_reader.h"
#include "scene/placement.h"

namespace vkm::kinds {

// What a placement sees: the description, and what its transform keeps.
struct Placing {
  const PrimitiveDesc& desc;
  std::optional<double> similarity;  // the uniform scale s when the linear part is s times a rotation
  bool axisAligned;                  // the linear part is diagonal (maps boxes to boxes)
  glm::dvec3 origin;                 // the world's origin in the scene's coordinates (SceneDesc::origin)

  glm::dvec3 point(glm::dvec3 p) const { return glm::dvec3(desc.worldFromObject * glm::dvec4(p, 1.0)); }
  glm::dvec3 direction(glm::dvec3 d) const { return glm::normalize(glm::dmat3(desc.worldFromObject) * d); }
};

// How big a primitive is in its own placement (before its transform).
struct KindExtent {
  BoundingSphere bound;  // radius < 0: unbounded (a plane)
  double smallest = 0;   // its thinnest feature (float resolves it only so far from the camera); 0: none
  double largest = 0;    // its largest length (float must be able to square it)
};

// For every Kind of the table:
//   JsonObject readKind(node, pointer, file, p)  its JSON fields into p (besides type, material and
//       transform, which every kind takes and the loader reads after), checked, with defaults; the
//       returned object names every key its objects may have
//   void placeKind(const Placing&, PlacedPrimitive& p)  p.record: its structs.h record's real4
//       members in order, in world space when the transform keeps the shape (then fold it in), else
//       in object space with p.objectFromWorld set
//   KindExtent kindExtent(const PrimitiveDesc& p)  its size, in object space
#define VKM_DECLARE_KIND_FUNCTIONS_(ID, Kind, kind, KIND, array, ANCHOR)                                    \
  JsonObject read##Kind(const Json& node, const std::string& pointer, const std::string& file, PrimitiveDesc& p); \
  void place##Kind(const Placing& how, PlacedPrimitive& p);                                                  \
  KindExtent kind##Extent(const PrimitiveDesc& p);
VKM_ANALYTIC_KINDS(VKM_DECLARE_KIND_FUNCTIONS_)
#undef VKM_DECLARE_KIND_FUNCTIONS_

// The three by kind (kinds/dispatch.cpp), each a switch over the table.
JsonObject readFields(PrimitiveKind kind, const Json& node, const std::string& pointer, const std::string& file,
                      PrimitiveDesc& p);
void place(const Placing& how, PlacedPrimitive& p);
KindExtent extent(const PrimitiveDesc& p);

// Object space: the record as described, the inverse transform kept.
inline void keepInObjectSpace(const Placing& how, PlacedPrimitive& p) {
  p.objectFromWorld = glm::inverse(how.desc.worldFromObject);
}

// Disks, cylinders, cones and capsules: a base point, an axis (a disk's normal), lengths that scale
// with it. Under a similarity all move to world space; otherwise they stay as described.
struct Axial {
  glm::dvec3 base, axis;
  double scale = 1;  // multiplies every length
};
inline Axial placeAxial(const Placing& how, PlacedPrimitive& p, glm::dvec3 base, glm::dvec3 axis) {
  if (!how.similarity) {
    keepInObjectSpace(how, p);
    return {base, axis, 1.0};
  }
  return {how.point(base), how.direction(axis), *how.similarity};
}

// Cylinders, cones and capsules: the fields they share, "base" and "axis" (unit).
inline void readBaseAndAxis(const JsonObject& o, PrimitiveDesc& p) {
  p.center = o.vec3("base", glm::dvec3(0));
  p.axis = o.direction("axis", glm::dvec3(0, 1, 0));
}

// Their records' first two members: base and radius, axis and height; returns the placement for
// any further lengths.
inline Axial placeBaseAxis(const Placing& how, PlacedPrimitive& p) {
  Axial a = placeAxial(how, p, how.desc.center, how.desc.axis);
  p.record[0] = glm::dvec4(a.base, how.desc.radius * a.scale);
  p.record[1] = glm::dvec4(a.axis, how.desc.height * a.scale);
  return a;
}

}  // namespace vkm::kinds
