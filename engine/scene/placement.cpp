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

PlacedPrimitive place(const PrimitiveDesc& d, uint32_t source) {
  PlacedPrimitive p{d.kind, d.material, source};
  const glm::dmat4& m = d.worldFromObject;
  glm::dmat3 linear(m);
  std::optional<double> s = similarityScale(linear);
  auto keepInObjectSpace = [&] { p.objectFromWorld = glm::inverse(m); };
  switch (d.kind) {
    case PrimitiveKind::Sphere:
      p.center = d.center;
      p.radius = d.radius;
      if (s) {
        p.center = apply(m, d.center);
        p.radius = d.radius * *s;
      } else {
        keepInObjectSpace();
      }
      break;
    case PrimitiveKind::Plane: {
      // A plane stays a plane under any affine map: normals go by the inverse transpose.
      glm::dvec3 point = apply(m, d.center);
      p.normal = glm::normalize(glm::transpose(glm::inverse(linear)) * d.normal);
      p.planeOffset = glm::dot(p.normal, point);
      p.center = point;
      break;
    }
    case PrimitiveKind::Box: {
      glm::dvec3 lo = d.center - 0.5 * d.size, hi = d.center + 0.5 * d.size;
      if (axisAligned(linear)) {
        glm::dvec3 a = apply(m, lo), b = apply(m, hi);
        p.boxMin = glm::min(a, b);
        p.boxMax = glm::max(a, b);
      } else {
        p.boxMin = lo;
        p.boxMax = hi;
        keepInObjectSpace();
      }
      break;
    }
    case PrimitiveKind::Disk:
    case PrimitiveKind::Cylinder:
    case PrimitiveKind::Cone:
    case PrimitiveKind::Capsule: {
      glm::dvec3 dir = d.kind == PrimitiveKind::Disk ? d.normal : d.axis;
      p.center = d.center;
      p.normal = dir;
      p.radius = d.radius;
      p.topRadius = d.topRadius;
      p.height = d.height;
      if (s) {
        p.center = apply(m, d.center);
        p.normal = glm::normalize(linear * dir);
        p.radius *= *s;
        p.topRadius *= *s;
        p.height *= *s;
      } else {
        keepInObjectSpace();
      }
      break;
    }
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
