#pragma once
// What the SDF files (sdf_parse, sdf_bounds, sdf_emit, sdf_evaluate) share about a node.
#include <glm/glm.hpp>

#include "scene/sdf.h"

namespace vkm::sdf_detail {

// A node's transform is a similarity with a uniform scale (parseNodeTransform): its factor.
inline double uniformScale(const glm::dmat4& m) { return glm::length(glm::dvec3(m[0])); }

inline bool isSmooth(SdfOp op) { return op >= SdfOp::SmoothUnion && op <= SdfOp::SmoothSubtraction; }

}  // namespace vkm::sdf_detail
