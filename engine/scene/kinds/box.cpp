// The axis-aligned box: a centre and edge lengths (compute/geometry/box.glsl, Box in structs.h).
#include <algorithm>

#include "core/text.h"
#include "scene/kinds/primitive_kind.h"

namespace vkm::kinds {

JsonObject readBox(const Json& node, const std::string& pointer, const std::string& file, PrimitiveDesc& p) {
  JsonObject o(node, pointer, file, {"type", "material", "transform", "center", "size"});
  p.center = o.vec3("center", glm::dvec3(0));
  p.size = o.has("size") && o.raw("size").is_number() ? glm::dvec3(o.positive("size")) : o.vec3("size", glm::dvec3(1));
  for (int i = 0; i < 3; ++i)
    if (!(p.size[i] > 0)) o.fail("size", "box edge lengths must be greater than 0, got " + formatNumber(p.size[i]));
  return o;
}

void placeBox(const Placing& how, PlacedPrimitive& p) {
  const PrimitiveDesc& d = how.desc;
  glm::dvec3 lo = d.center - 0.5 * d.size, hi = d.center + 0.5 * d.size;
  if (how.axisAligned) {  // still a box along the world's axes
    glm::dvec3 a = how.point(lo), b = how.point(hi);
    lo = glm::min(a, b);
    hi = glm::max(a, b);
  } else {
    keepInObjectSpace(how, p);
  }
  p.record[0] = glm::dvec4(lo, 0.0);
  p.record[1] = glm::dvec4(hi, 0.0);
}

KindExtent boxExtent(const PrimitiveDesc& p) {
  return {{p.center, glm::length(p.size) * 0.5}, std::min({p.size.x, p.size.y, p.size.z}),
          std::max({p.size.x, p.size.y, p.size.z})};
}

}  // namespace vkm::kinds
