#include "scene/placement.h"

#include <algorithm>
#include <cmath>

#include "scene/kinds/primitive_kind.h"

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

PlacedPrimitive place(const PrimitiveDesc& d, uint32_t source, glm::dvec3 origin) {
  PlacedPrimitive p{d.kind, d.material, source};
  glm::dmat3 linear(d.worldFromObject);
  kinds::Placing how{d, similarityScale(linear), axisAligned(linear), origin};
  kinds::place(how, p);
  return p;
}

}  // namespace

PlacedScene placeScene(const SceneDesc& scene) {
  PlacedScene placed;
  for (uint32_t i = 0; i < scene.primitives.size(); ++i)
    placed.primitives.push_back(place(scene.primitives[i], i, scene.origin));
  std::stable_sort(placed.primitives.begin(), placed.primitives.end(),
                   [](const auto& a, const auto& b) { return a.kind < b.kind; });
  for (const auto& p : placed.primitives) ++placed.kindCounts[static_cast<size_t>(p.kind)];
  return placed;
}

}  // namespace vkm
