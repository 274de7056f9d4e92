#pragma once
// A camera as a scene file or a model file gives it.
#include <glm/glm.hpp>

namespace vkm {

struct CameraDesc {
  glm::dvec3 position{0, 1, 5};
  glm::dvec3 lookAt{0, 0, 0};
  glm::dvec3 up{0, 1, 0};
  double fovY = 45;  // vertical field of view, degrees
};

}  // namespace vkm
