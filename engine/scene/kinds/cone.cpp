// The capped cone (a frustum): a base centre, an axis, base and top radii and a height
// (compute/geometry/cone.glsl, Cone in structs.h).
#include <algorithm>
#include <cmath>

#include "scene/kinds/primitive_kind.h"

namespace vkm::kinds {

JsonObject readCone(const Json& node, const std::string& pointer, const std::string& file, PrimitiveDesc& p) {
  JsonObject o(node, pointer, file, {"type", "material", "transform", "base", "axis", "radius", "top_radius", "height"});
  readBaseAndAxis(o, p);
  p.radius = o.nonNegative("radius", 1.0);
  p.topRadius = o.nonNegative("top_radius", 0.0);
  if (!(p.radius > 0 || p.topRadius > 0)) o.fail("radius", "radius and top_radius cannot both be 0");
  p.height = o.positive("height", 1.0);
  return o;
}

void placeCone(const Placing& how, PlacedPrimitive& p) {
  Axial a = placeBaseAxis(how, p);
  p.record[2] = glm::dvec4(how.desc.topRadius * a.scale, 0.0, 0.0, 0.0);
}

KindExtent coneExtent(const PrimitiveDesc& p) {
  double r = std::max(p.radius, p.topRadius);
  return {{p.center + p.axis * (p.height * 0.5), std::hypot(r, p.height * 0.5)}, std::min(r, p.height),
          std::max(r, p.height)};
}

}  // namespace vkm::kinds
