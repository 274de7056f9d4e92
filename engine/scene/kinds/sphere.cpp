// The sphere: a centre and a radius (compute/geometry/sphere.glsl, Sphere in structs.h).
#include "scene/kinds/primitive_kind.h"

namespace vkm::kinds {

JsonObject readSphere(const Json& node, const std::string& pointer, const std::string& file, PrimitiveDesc& p) {
  JsonObject o(node, pointer, file, {"type", "material", "transform", "center", "radius"});
  p.center = o.vec3("center", glm::dvec3(0));
  p.radius = o.positive("radius", 1.0);
  return o;
}

void placeSphere(const Placing& how, PlacedPrimitive& p) {
  const PrimitiveDesc& d = how.desc;
  if (how.similarity) {
    p.record[0] = glm::dvec4(how.point(d.center), d.radius * *how.similarity);
  } else {
    p.record[0] = glm::dvec4(d.center, d.radius);  // an ellipsoid: the sphere in object space
    keepInObjectSpace(how, p);
  }
}

KindExtent sphereExtent(const PrimitiveDesc& p) { return {{p.center, p.radius}, p.radius, p.radius}; }

}  // namespace vkm::kinds
