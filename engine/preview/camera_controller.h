#pragma once
// Interactive camera: orbit (left drag), pan (middle drag or shift + left), dolly (wheel), fly
// (WASD + QE), reset (R) and frame the scene (F). Speeds scale with the scene's bounds.
#include <glm/glm.hpp>

#include "scene/scene_bounds.h"
#include "scene/scene_desc.h"

namespace vkm {

class CameraController {
 public:
  void reset(const CameraDesc& camera, const SceneBounds& bounds);
  const CameraDesc& camera() const { return camera_; }

  void orbit(double dxPixels, double dyPixels);
  void pan(double dxPixels, double dyPixels, double viewportHeight);
  void dolly(double wheelSteps);
  void fly(glm::dvec3 localDirection, double seconds);  // x right, y up, z forward
  void frame(const SceneBounds& bounds, double aspect); // look at the whole scene

 private:
  CameraDesc camera_;
  CameraDesc initial_;
  SceneBounds bounds_;
};

}  // namespace vkm
