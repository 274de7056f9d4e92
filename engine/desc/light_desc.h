#pragma once
// A light as a scene file or a model file (glTF KHR_lights_punctual) gives it.
#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace vkm {

enum class LightKind : uint32_t { Point, Directional, Spot, Warn };

enum class LightShapeKind : uint32_t { None, Sphere, Disk, Panel };

struct LightShapeDesc {
  LightShapeKind kind = LightShapeKind::None;
  double radius = 0.1;              // sphere, disk
  bool twoSided = false;            // disk, panel: both sides emit (else the side the light faces)
  bool castsShadows = true;         // on the other lights' shadow rays
  // A material of the scene's for the shape to reflect other lights with (its emission is the
  // light's intensity either way); none: the shape only emits.
  std::optional<uint32_t> material;
  uint32_t primitive = 0;           // its index in SceneDesc::primitives (set by addLightShapes)
};

struct LightDesc {
  LightKind kind = LightKind::Point;
  std::string where;
  glm::dvec3 position{0, 10, 0};
  glm::dvec3 direction{0, -1, 0};   // unit, the direction the light travels
  glm::dvec3 intensity{1.0};
  glm::dvec3 attenuation{1, 0, 0};  // a0, a1, a2
  double coneAngle = 30;            // spot: half-angle theta_l, degrees
  double coneExponent = 1;          // spot: a of cos^a(phi); Warn: p of cos^p(phi)
  // Warn: a rectangle of `size` centred at `position`, facing `direction`, its own x axis `right`.
  glm::dvec2 size{1, 1};
  glm::dvec3 right{1, 0, 0};        // unit, perpendicular to direction
  glm::uvec2 grid{4, 4};
  uint32_t samples = 0;             // Warn: grid points shadow-tested per camera sample (0: all)
  double cutoff = 90;               // cone cut-off half-angle, degrees (90: none)
  glm::dvec3 flapMin{-1e30}, flapMax{1e30};  // in the light's frame: x along right, z along direction
  bool castsShadows = true;
  double penumbra = 0;              // > 0: soft shadows from SDF occluders, penumbra factor k (larger: harder)
  // What a camera or mirror sees of the light: nothing by default; a sphere or disk (point and spot
  // lights) or the emitter panel (Warn), added to the scene as a primitive that emits.
  LightShapeDesc shape;
};

}  // namespace vkm
