#include "preview/camera_controller.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vkm {

void CameraController::reset(const CameraDesc& camera, const SceneBounds& bounds) {
  camera_ = initial_ = camera;
  bounds_ = bounds;
}

void CameraController::orbit(double dx, double dy) {
  glm::dvec3 offset = camera_.position - camera_.lookAt;
  double distance = glm::length(offset);
  glm::dvec3 up = glm::normalize(camera_.up);
  glm::dvec3 dir = offset / distance;
  double yaw = -dx * 0.005, pitch = -dy * 0.005;
  // Yaw about the up axis, pitch about the camera's right axis, kept off the poles.
  auto rotate = [](glm::dvec3 v, glm::dvec3 axis, double a) {
    return v * std::cos(a) + glm::cross(axis, v) * std::sin(a) + axis * glm::dot(axis, v) * (1 - std::cos(a));
  };
  dir = rotate(dir, up, yaw);
  glm::dvec3 right = glm::normalize(glm::cross(up, dir));
  glm::dvec3 pitched = rotate(dir, right, pitch);
  if (std::abs(glm::dot(pitched, up)) < 0.995) dir = pitched;
  camera_.position = camera_.lookAt + dir * distance;
}

void CameraController::pan(double dx, double dy, double viewportHeight) {
  glm::dvec3 forward = glm::normalize(camera_.lookAt - camera_.position);
  glm::dvec3 right = glm::normalize(glm::cross(forward, camera_.up));
  glm::dvec3 up = glm::cross(right, forward);
  double distance = glm::length(camera_.lookAt - camera_.position);
  double perPixel = 2 * distance * std::tan(glm::radians(camera_.fovY) * 0.5) / std::max(viewportHeight, 1.0);
  glm::dvec3 move = (-dx * right + dy * up) * perPixel;
  camera_.position += move;
  camera_.lookAt += move;
}

void CameraController::dolly(double steps) {
  glm::dvec3 offset = camera_.position - camera_.lookAt;
  double distance = std::max(glm::length(offset) * std::pow(0.9, steps), bounds_.radius * 1e-4);
  camera_.position = camera_.lookAt + glm::normalize(offset) * distance;
}

void CameraController::fly(glm::dvec3 local, double seconds) {
  glm::dvec3 forward = glm::normalize(camera_.lookAt - camera_.position);
  glm::dvec3 right = glm::normalize(glm::cross(forward, camera_.up));
  glm::dvec3 up = glm::cross(right, forward);
  glm::dvec3 move = (local.x * right + local.y * up + local.z * forward) * (bounds_.radius * seconds);
  camera_.position += move;
  camera_.lookAt += move;
}

void CameraController::frame(const SceneBounds& bounds, double aspect) { camera_ = framedCamera(camera_, bounds, aspect); }

}  // namespace vkm
