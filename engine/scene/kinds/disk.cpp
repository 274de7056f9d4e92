// The disk: a centre, a normal and a radius (compute/geometry/disk.glsl, Disk in structs.h).
#include "scene/kinds/primitive_kind.h"

namespace vkm::kinds {

JsonObject readDisk(const Json& node, const std::string& pointer, const std::string& file, PrimitiveDesc& p) {
  JsonObject o(node, pointer, file, {"type", "material", "transform", "center", "normal", "radius"});
  p.center = o.vec3("center", glm::dvec3(0));
  p.normal = o.direction("normal", glm::dvec3(0, 1, 0));
  p.radius = o.positive("radius", 1.0);
  return o;
}

void placeDisk(const Placing& how, PlacedPrimitive& p) {
  Axial a = placeAxial(how, p, how.desc.center, how.desc.normal);
  p.record[0] = glm::dvec4(a.base, how.desc.radius * a.scale);
  p.record[1] = glm::dvec4(a.axis, 0.0);
}

KindExtent diskExtent(const PrimitiveDesc& p) { return {{p.center, p.radius}, p.radius, p.radius}; }

}  // namespace vkm::kinds
