// The capsule: every point within a radius of a segment, from a base along an axis for a height
// (compute/geometry/capsule.glsl, Capsule in structs.h).
#include <algorithm>

#include "scene/kinds/primitive_kind.h"

namespace vkm::kinds {

JsonObject readCapsule(const Json& node, const std::string& pointer, const std::string& file, PrimitiveDesc& p) {
  JsonObject o(node, pointer, file, {"type", "material", "transform", "base", "axis", "radius", "height"});
  p.center = o.vec3("base", glm::dvec3(0));
  p.axis = o.direction("axis", glm::dvec3(0, 1, 0));
  p.radius = o.positive("radius", 0.5);
  p.height = o.nonNegative("height", 1.0);  // 0: a sphere
  return o;
}

void placeCapsule(const Placing& how, PlacedPrimitive& p) {
  Axial a = placeAxial(how, p, how.desc.center, how.desc.axis);
  p.record[0] = glm::dvec4(a.base, how.desc.radius * a.scale);
  p.record[1] = glm::dvec4(a.axis, how.desc.height * a.scale);
}

KindExtent capsuleExtent(const PrimitiveDesc& p) {
  return {{p.center + p.axis * (p.height * 0.5), p.height * 0.5 + p.radius}, p.radius, std::max(p.radius, p.height)};
}

}  // namespace vkm::kinds
