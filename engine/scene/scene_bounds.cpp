#include "scene/scene_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh/triangle_mesh.h"
#include "scene/kinds/primitive_kind.h"
#include "scene/sdf.h"

namespace vkm {

SceneBounds sceneBounds(const SceneDesc& scene) {
  SceneBounds b;
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  auto add = [&](glm::dvec3 p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    b.empty = false;
  };
  for (const PrimitiveDesc& p : scene.primitives) {
    if (p.shapeOfLight != PrimitiveDesc::kNotALightShape) continue;
    // A sphere around the primitive in its own placement, its box's corners through the transform;
    // unbounded kinds (planes) are left out.
    BoundingSphere sphere = kinds::extent(p).bound;
    if (sphere.radius < 0) continue;
    glm::dvec3 c = sphere.center;
    double r = sphere.radius;
    for (int k = 0; k < 8; ++k) {
      glm::dvec3 corner = c + glm::dvec3(k & 1 ? r : -r, k & 2 ? r : -r, k & 4 ? r : -r);
      add(glm::dvec3(p.worldFromObject * glm::dvec4(corner, 1.0)));
    }
  }
  for (const SdfObjectDesc& o : scene.sdfObjects) {
    BoundingSphere s = sdfBound(o.root);
    if (s.radius < 0) continue;
    add(s.center - s.radius);
    add(s.center + s.radius);
  }
  for (const MeshInstanceDesc& instance : scene.meshInstances) {
    const TriangleMesh& mesh = *scene.meshes[instance.mesh].mesh;
    glm::dvec3 mlo(std::numeric_limits<double>::max()), mhi(-std::numeric_limits<double>::max());
    for (const glm::vec3& p : mesh.positions) {
      mlo = glm::min(mlo, glm::dvec3(p));
      mhi = glm::max(mhi, glm::dvec3(p));
    }
    for (int k = 0; k < 8; ++k) {
      glm::dvec3 corner(k & 1 ? mhi.x : mlo.x, k & 2 ? mhi.y : mlo.y, k & 4 ? mhi.z : mlo.z);
      add(glm::dvec3(instance.worldFromObject * glm::dvec4(corner, 1.0)));
    }
  }
  if (b.empty) {
    b.center = scene.camera.lookAt;
    b.radius = std::max(glm::length(scene.camera.position - scene.camera.lookAt), 1e-6);
    b.lo = b.center - b.radius;
    b.hi = b.center + b.radius;
    return b;
  }
  b.lo = lo;
  b.hi = hi;
  b.center = (lo + hi) * 0.5;
  b.radius = std::max(glm::length(hi - lo) * 0.5, 1e-9 * std::max(1.0, glm::length(b.center)));
  return b;
}

CameraDesc framedCamera(const CameraDesc& camera, const SceneBounds& bounds, double aspect, double margin) {
  CameraDesc c = camera;
  glm::dvec3 offset = camera.position - camera.lookAt;
  glm::dvec3 dir = glm::length(offset) > 0 ? glm::normalize(offset) : glm::dvec3(0, 0, 1);
  double tanY = std::tan(glm::radians(camera.fovY) * 0.5), tanX = tanY * aspect;
  // The nearest distance from which every corner of the box lies inside both fields of view (a
  // corner at (x, y) across and z towards the camera needs d >= z + |x| / tanX and z + |y| / tanY),
  // the margin widening the view; never inside the bounding sphere.
  glm::dvec3 up = camera.up - dir * glm::dot(camera.up, dir);
  up = glm::length(up) > 0 ? glm::normalize(up) : glm::dvec3(0, 1, 0);
  glm::dvec3 right = glm::cross(up, dir);
  double distance = bounds.radius * 1.01;
  for (int k = 0; k < 8; ++k) {
    glm::dvec3 corner(k & 1 ? bounds.hi.x : bounds.lo.x, k & 2 ? bounds.hi.y : bounds.lo.y, k & 4 ? bounds.hi.z : bounds.lo.z);
    glm::dvec3 r = corner - bounds.center;
    double z = glm::dot(r, dir);
    distance = std::max({distance, z + margin * std::abs(glm::dot(r, right)) / tanX, z + margin * std::abs(glm::dot(r, up)) / tanY});
  }
  c.lookAt = bounds.center;
  c.position = bounds.center + dir * distance;
  return c;
}

}  // namespace vkm
