#pragma once
// The C++ view of compute/shared/structs.h, instantiated for float and for double storage.
// layout.cpp checks every size and offset against std430.
#include <cstddef>
#include <cstdint>

#include "shared/constants.h"

namespace vkm::gpu {

// A real4 aligned like its std430 counterpart (vec4: 16 bytes, dvec4: 32 bytes).
template <typename Real>
struct alignas(4 * sizeof(Real)) Real4 {
  Real x = 0, y = 0, z = 0, w = 0;
};

template <typename Real>
struct Layout {
  using real = Real;
  using real4 = Real4<Real>;
  using uint = std::uint32_t;
  using f32x4 = Real4<float>;
#include "shared/structs.h"
};

using LayoutF = Layout<float>;
using LayoutD = Layout<double>;

}  // namespace vkm::gpu
