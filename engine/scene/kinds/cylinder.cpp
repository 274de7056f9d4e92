// The capped cylinder: a base centre, an axis, a radius and a height (compute/geometry/cylinder.glsl,
// Cylinder in structs.h).
#include <algorithm>
#include <cmath>

#include "scene/kinds/primitive_kind.h"

namespace vkm::kinds {

JsonObject readCylinder(const Json& node, const std::string& pointer, const std::string& file, PrimitiveDesc& p) {
  JsonObject o(node, pointer, file, {"type", "material", "transform", "base", "axis", "radius", "height"});
  readBaseAndAxis(o, p);
  p.radius = o.positive("radius", 1.0);
  p.height = o.positive("height", 1.0);
  return o;
}

void placeCylinder(const Placing& how, PlacedPrimitive& p) {
  placeBaseAxis(how, p);
}

KindExtent cylinderExtent(const PrimitiveDesc& p) {
  return {{p.center + p.axis * (p.height * 0.5), std::hypot(p.radius, p.height * 0.5)}, std::min(p.radius, p.height),
          std::max(p.radius, p.height)};
}

}  // namespace vkm::kinds
