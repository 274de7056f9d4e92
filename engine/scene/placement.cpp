#include "scene/placement.h"

#include <algorithm>
#include <cmath>

namespace vkm {
namespace {

// The uniform scale s when the linear part is s times an orthogonal matrix, else nullopt.
std::optional<double> similarityScale(const glm::dmat3& m) {
  glm::dmat3 g = glm::transpose(m) * m;
  double s2 = (g[0][0] + g[1][1] + g[2][2]) / 3.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(g[i][j] - (i == j ? s2 : 0.0)) > 1e-12 * s2) return std::nullopt;
  return std::sqrt(s2);
}

bool axisAligned(const glm::dmat3& m) {
  double scale = std::max({std::abs(m[0][0]), std::abs(m[1][1]), std::abs(m[2][2])});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j && std::abs(m[i][j]) > 1e-15 * scale) return false;
  return true;
}

glm::dvec3 apply(const glm::dmat4& m, glm::dvec3 p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

// Each kind's placement into p: in world space where the transform keeps its shape (a
// similarity for round kinds, an axis-aligned map for boxes, anything for planes), else in object
// space with p.objectFromWorld.
void placeSphere(const PrimitiveDesc& d, std::optional<double> s, PlacedPrimitive& p) {
  p.center = d.center;
  p.radius = d.radius;
  if (s) {
    p.center = apply(d.worldFromObject, d.center);
    p.radius = d.radius * *s;
  } else {
    p.objectFromWorld = glm::inverse(d.worldFromObject);
  }
}

void placePlane(const PrimitiveDesc& d, PlacedPrimitive& p) {
  // A plane stays a plane under any affine map: normals go by the inverse transpose.
  glm::dvec3 point = apply(d.worldFromObject, d.center);
  p.normal = glm::normalize(glm::transpose(glm::inverse(glm::dmat3(d.worldFromObject))) * d.normal);
  p.planeOffset = glm::dot(p.normal, point);
  p.center = point;
}

void placeBox(const PrimitiveDesc& d, PlacedPrimitive& p) {
  const glm::dmat4& m = d.worldFromObject;
  glm::dvec3 lo = d.center - 0.5 * d.size, hi = d.center + 0.5 * d.size;
  if (axisAligned(glm::dmat3(m))) {
    glm::dvec3 a = apply(m, lo), b = apply(m, hi);
    p.boxMin = glm::min(a, b);
    p.boxMax = glm::max(a, b);
  } else {
    p.boxMin = lo;
    p.boxMax = hi;
    p.objectFromWorld = glm::inverse(m);
  }
}

// Disks, cylinders, cones and capsules: a base point, an axis (a disk's normal), radii, a height.
void placeAxial(const PrimitiveDesc& d, std::optional<double> s, PlacedPrimitive& p) {
  glm::dvec3 dir = d.kind == PrimitiveKind::Disk ? d.normal : d.axis;
  p.center = d.center;
  p.normal = dir;
  p.radius = d.radius;
  p.topRadius = d.topRadius;
  p.height = d.height;
  if (s) {
    p.center = apply(d.worldFromObject, d.center);
    p.normal = glm::normalize(glm::dmat3(d.worldFromObject) * dir);
    p.radius *= *s;
    p.topRadius *= *s;
    p.height *= *s;
  } else {
    p.objectFromWorld = glm::inverse(d.worldFromObject);
  }
}

PlacedPrimitive place(const PrimitiveDesc& d, uint32_t source) {
  PlacedPrimitive p{d.kind, d.material, source};
  std::optional<double> s = similarityScale(glm::dmat3(d.worldFromObject));
  switch (d.kind) {
    case PrimitiveKind::Sphere: placeSphere(d, s, p); break;
    case PrimitiveKind::Plane: placePlane(d, p); break;
    case PrimitiveKind::Box: placeBox(d, p); break;
    case PrimitiveKind::Disk:
    case PrimitiveKind::Cylinder:
    case PrimitiveKind::Cone:
    case PrimitiveKind::Capsule: placeAxial(d, s, p); break;
  }
  return p;
}

}  // namespace

PlacedScene placeScene(const SceneDesc& scene) {
  PlacedScene placed;
  for (uint32_t i = 0; i < scene.primitives.size(); ++i) placed.primitives.push_back(place(scene.primitives[i], i));
  std::stable_sort(placed.primitives.begin(), placed.primitives.end(),
                   [](const auto& a, const auto& b) { return a.kind < b.kind; });
  for (const auto& p : placed.primitives) ++placed.kindCounts[static_cast<size_t>(p.kind)];
  return placed;
}

}  // namespace vkm
