// The capsule: every point within a radius of a segment, from a base along an axis for a height
// (compute/geometry/capsule.glsl, Capsule in structs.h).
#include <algorithm>

#include "scene/kinds/primitive_kind.h"

namespace vkm::kinds {

JsonObject readCapsule(const Json& node, const std::string& pointer, const std::string& file, PrimitiveDesc& p) {
  JsonObject o(node, pointer, file, {"type", "material", "transform", "base", "axis", "radius", "height"});
  readBaseAndAxis(o, p);
  p.radius = o.positive("radius", 0.5);
  p.height = o.nonNegative("height", 1.0);  // 0: a sphere
  return o;
}

void placeCapsule(const Placing& how, PlacedPrimitive& p) {
  placeBaseAxis(how, p);
}

KindExtent capsuleExtent(const PrimitiveDesc& p) {
  return {{p.center + p.axis * (p.height * 0.5), p.height * 0.5 + p.radius}, p.radius, std::max(p.radius, p.height)};
}

}  // namespace vkm::kinds
