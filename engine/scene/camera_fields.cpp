#include "scene/camera_fields.h"


namespace vkm {

CameraEdit readCameraEdit(const JsonObject& cam) {
  CameraEdit e;
  if (cam.has("position")) e.position = cam.vec3("position");
  if (cam.has("look_at")) e.lookAt = cam.vec3("look_at");
  if (cam.has("up")) e.up = cam.direction("up");
  if (cam.has("fov")) e.fovY = cam.number("fov");
  return e;
}

CameraDesc applyCameraEdit(CameraDesc c, const CameraEdit& e, const std::string& file, const std::string& pointer) {
  c.position = e.position.value_or(c.position);
  c.lookAt = e.lookAt.value_or(c.lookAt);
  c.up = e.up.value_or(c.up);
  c.fovY = e.fovY.value_or(c.fovY);
  auto fail = [&](const char* field, const std::string& reason) { failAt(file, pointer + "/" + field, reason); };
  if (!(c.fovY > 0 && c.fovY < 180)) fail("fov", "must be in (0, 180) degrees, got " + formatNumber(c.fovY));
  glm::dvec3 view = c.lookAt - c.position;
  if (!(glm::length(view) > 0)) fail("look_at", "must differ from the camera position");
  glm::dvec3 side = glm::cross(view / glm::length(view), c.up);
  if (!(glm::length(side) > 1e-9)) fail("up", "must not be parallel to the view direction");
  return c;
}

CameraDesc parseCameraFields(const JsonObject& cam, CameraDesc base) {
  return applyCameraEdit(base, readCameraEdit(cam), cam.file(), cam.pointer());
}

}  // namespace vkm
