#pragma once
// An affine map as the shaders read it (Transform, MeshInstance; compute/common/affine.glsl): the
// three rows of its 3x4 part, row i = (m[0][i], m[1][i], m[2][i], m[3][i]) of glm's column-major
// matrix, each a real4 whose w is the translation.
#include <array>
#include <glm/glm.hpp>

#include "gpu/layout.h"

namespace vkm::gpu {

template <typename L>
std::array<typename L::real4, 3> affineRows(const glm::dmat4& m) {
  using R = typename L::real;
  std::array<typename L::real4, 3> rows;
  for (int r = 0; r < 3; ++r) rows[size_t(r)] = {R(m[0][r]), R(m[1][r]), R(m[2][r]), R(m[3][r])};
  return rows;
}

}  // namespace vkm::gpu
