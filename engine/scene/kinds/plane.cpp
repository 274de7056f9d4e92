// The plane: a point and a normal (compute/geometry/plane.glsl, Plane in structs.h).
#include <cmath>

#include "scene/kinds/primitive_kind.h"

namespace vkm::kinds {
namespace {

// compute/scene/uv.glsl's planar texture coordinates of point p (its tangentFrame, in double).
glm::dvec2 planeUv(glm::dvec3 n, glm::dvec3 p) {
  glm::dvec3 helper = std::abs(n.z) < 0.999 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0);
  glm::dvec3 t1 = glm::normalize(glm::cross(n, helper));
  if (std::abs(n.z) < 0.999 && std::abs(n.y) > 0.999) t1 = glm::dvec3(n.y > 0 ? 1 : -1, 0, 0);
  glm::dvec3 t2 = glm::cross(t1, n);
  return {glm::dot(p, t1), glm::dot(p, t2)};
}

}  // namespace

JsonObject readPlane(const Json& node, const std::string& pointer, const std::string& file, PrimitiveDesc& p) {
  JsonObject o(node, pointer, file, {"type", "material", "transform", "point", "normal"});
  p.center = o.vec3("point", glm::dvec3(0));
  p.normal = o.direction("normal", glm::dvec3(0, 1, 0));
  return o;
}

void placePlane(const Placing& how, PlacedPrimitive& p) {
  // A plane stays a plane under any affine map: normals go by the inverse transpose.
  const PrimitiveDesc& d = how.desc;
  glm::dvec3 point = how.point(d.center);
  glm::dvec3 n = glm::normalize(glm::transpose(glm::inverse(glm::dmat3(d.worldFromObject))) * d.normal);
  p.record[0] = glm::dvec4(n, glm::dot(n, point));
  // Texture coordinates are world distances along the plane's tangent frame; the shader measures
  // them from the scene's coordinate 0, the world's origin.
  p.record[1] = glm::dvec4(planeUv(n, how.origin), 0.0, 0.0);
}

KindExtent planeExtent(const PrimitiveDesc&) { return {}; }

}  // namespace vkm::kinds
