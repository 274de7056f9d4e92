#pragma once
// The C++ view of compute/shared/hash_noise.h (PCG hash, gradient noise), in double: the same text
// the shaders compile, so the CPU twin of an SDF displaces exactly as the GPU does.
#include <cstdint>
#include <glm/glm.hpp>

namespace vkm::shared {

using uint = std::uint32_t;
using real = double;
using vec3r = glm::dvec3;
using glm::ivec3;
using glm::floor;
using glm::mix;
constexpr real R(double v) { return v; }

#define VKM_SHARED_FN inline
#include "shared/hash_noise.h"
#undef VKM_SHARED_FN

}  // namespace vkm::shared
