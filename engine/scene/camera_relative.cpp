#include "scene/camera_relative.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene/json_reader.h"
#include "scene/kinds/primitive_kind.h"

namespace vkm {

CameraDesc cameraRelative(CameraDesc camera, glm::dvec3 origin) {
  camera.position -= origin;
  camera.lookAt -= origin;
  return camera;
}

glm::dvec3 renderOrigin(glm::dvec3 camera) {
  double magnitude = std::max({std::abs(camera.x), std::abs(camera.y), std::abs(camera.z)});
  if (!(magnitude >= 64)) return glm::dvec3(0);
  int exponent = 0;
  std::frexp(magnitude, &exponent);  // magnitude in [2^(exponent - 1), 2^exponent)
  double cell = std::ldexp(1.0, exponent - 1 - 20);
  return glm::round(camera / cell) * cell;
}

SceneDesc cameraRelative(const SceneDesc& scene, glm::dvec3 origin) {
  SceneDesc out = scene;
  glm::dvec3 shift = origin - scene.origin;
  if (shift == glm::dvec3(0)) return out;
  glm::dmat4 move = glm::translate(glm::dmat4(1.0), -shift);
  out.origin = origin;
  out.camera = cameraRelative(scene.camera, shift);
  for (PrimitiveDesc& p : out.primitives) p.worldFromObject = move * p.worldFromObject;
  for (MeshInstanceDesc& m : out.meshInstances) m.worldFromObject = move * m.worldFromObject;
  for (LightDesc& l : out.lights) l.position -= shift;
  return out;
}

FloatRange checkFloatRange(const SceneDesc& scene) {
  FloatRange out;
  const double squarable = std::sqrt(double(std::numeric_limits<float>::max()));
  double worstRatio = 0, worstDistance = 0;
  std::string worstWhere;
  auto consider = [&](const std::string& where, glm::dvec3 position, double size) {
    if (!(size > 0)) return;
    double distance = glm::length(position - scene.camera.position);
    if (distance / size > worstRatio) {
      worstRatio = distance / size;
      worstDistance = distance;
      worstWhere = where;
    }
  };
  for (const PrimitiveDesc& p : scene.primitives) {
    double scale = std::cbrt(std::abs(glm::determinant(glm::dmat3(p.worldFromObject))));
    kinds::KindExtent size = kinds::extent(p);
    if (out.error.empty() && size.largest * scale > squarable)
      out.error = scene.file + ": " + p.where + ": a size of " + formatNumber(size.largest * scale) +
                  " is beyond what float can square (" + formatNumber(squarable) +
                  "); render this scene in double precision";
    if (size.bound.radius >= 0)
      consider(p.where, glm::dvec3(p.worldFromObject * glm::dvec4(size.bound.center, 1.0)), size.smallest * scale);
  }
  for (const SdfObjectDesc& o : scene.sdfObjects) {
    BoundingSphere b = sdfBound(o.root);
    consider(o.where, b.center, b.radius);
  }
  if (worstRatio > 8388608.0)
    out.warning = scene.file + ": " + worstWhere + " lies " + formatNumber(worstDistance) + " from the camera, " +
                  formatNumber(worstRatio) +
                  " times its own size: beyond 2^23 float cannot resolve it at that distance; render it in double precision";
  return out;
}

}  // namespace vkm
