#pragma once
// A camera's fields as a scene or job file writes them (position, look_at, up, fov): read into an
// edit, then applied over a camera (the default, a model file's or the scene's) and validated.
#include <optional>
#include <string>

#include "desc/camera_desc.h"
#include "scene/json_reader.h"

namespace vkm {

CameraEdit readCameraEdit(const JsonObject& cam);
// The edit over `base`, validated: a failure names `file` and the field under `pointer` (the
// camera object's JSON pointer).
CameraDesc applyCameraEdit(CameraDesc base, const CameraEdit& edit, const std::string& file, const std::string& pointer);
// Both: the camera fields of `cam` over `base`.
CameraDesc parseCameraFields(const JsonObject& cam, CameraDesc base);

}  // namespace vkm
