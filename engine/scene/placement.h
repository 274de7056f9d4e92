#pragma once
// Resolves every primitive's placement and transform into the record the shader intersects: in
// world space whenever the transform allows it (every similarity, and any affine map of a plane),
// otherwise in object space with an objectFromWorld matrix. Kept in double; the GPU packer
// narrows to the build's precision.
#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "scene/scene_desc.h"

namespace vkm {

inline constexpr size_t kMaxRecordVectors = 4;  // real4 members of the largest record

struct PlacedPrimitive {
  PrimitiveKind kind;
  uint32_t material;
  uint32_t source;                    // index in SceneDesc::primitives
  // The kind's structs.h record, its real4 members in order (scene/kinds/KIND.cpp's placeKind).
  std::array<glm::dvec4, kMaxRecordVectors> record{};
  std::optional<glm::dmat4> objectFromWorld;  // set when the record is in object space
};

struct PlacedScene {
  std::vector<PlacedPrimitive> primitives;    // sorted by kind (stable), as the shader expects
  std::array<uint32_t, kPrimitiveKindCount> kindCounts{};
};

PlacedScene placeScene(const SceneDesc& scene);

}  // namespace vkm
