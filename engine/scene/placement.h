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

struct PlacedPrimitive {
  PrimitiveKind kind;
  uint32_t material;
  uint32_t source;                    // index in SceneDesc::primitives
  glm::dvec3 center{0};               // sphere/disk centre, cylinder/cone base
  glm::dvec3 normal{0, 1, 0};         // plane, disk; cylinder/cone axis
  glm::dvec3 boxMin{0}, boxMax{0};
  double radius = 0, topRadius = 0, height = 0, planeOffset = 0;
  std::optional<glm::dmat4> objectFromWorld;  // set when the record is in object space
};

struct PlacedScene {
  std::vector<PlacedPrimitive> primitives;    // sorted by kind (stable), as the shader expects
  std::array<uint32_t, kPrimitiveKindCount> kindCounts{};
};

PlacedScene placeScene(const SceneDesc& scene);

}  // namespace vkm
