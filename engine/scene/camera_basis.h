#pragma once
// The pinhole camera's frame: the one definition the GPU packer, the tests' reference rays and the
// benchmarks share.
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

#include <cmath>

#include "scene/scene_desc.h"

namespace vkm {

struct CameraBasis {
  glm::dvec3 forward, right, up;  // unit, right-handed: right = forward x up
  double tanHalfFov;              // tan of half the vertical field of view
};

inline CameraBasis cameraBasis(const CameraDesc& cam) {
  glm::dvec3 forward = glm::normalize(cam.lookAt - cam.position);
  glm::dvec3 right = glm::normalize(glm::cross(forward, cam.up));
  return {forward, right, glm::cross(right, forward), std::tan(glm::radians(cam.fovY) * 0.5)};
}

}  // namespace vkm
