#pragma once
// A camera as a scene file or a model file gives it.
#include <glm/glm.hpp>

#include <optional>

namespace vkm {

struct CameraDesc {
  glm::dvec3 position{0, 1, 5};
  glm::dvec3 lookAt{0, 0, 0};
  glm::dvec3 up{0, 1, 0};
  double fovY = 45;  // vertical field of view, degrees
};

// The fields a file sets over a camera (the default, a model file's, the scene's); unset ones keep it.
struct CameraEdit {
  std::optional<glm::dvec3> position, lookAt, up;
  std::optional<double> fovY;
};

}  // namespace vkm
