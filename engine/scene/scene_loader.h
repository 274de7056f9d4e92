#pragma once
#include <string>

#include "scene/scene_desc.h"
#include "scene/json_reader.h"

namespace vkm {

// Parses and validates a scene file. Throws Error(Input) naming the file, JSON pointer and reason.
SceneDesc loadScene(const std::string& path);
// Same, from JSON text; `file` names it in messages.
SceneDesc parseScene(const std::string& text, const std::string& file);
SceneDesc sceneFromJson(const Json& root, const std::string& file);
// The scene `vkmarch render` draws without arguments (scenes/default.json, embedded).
SceneDesc defaultScene();

// A canonical text of the scene file (its JSON re-serialised, so whitespace does not matter), or
// of the built-in default scene for an empty path: what persistent keys of a scene's results use.
std::string sceneIdentity(const std::string& path);
// Camera fields of `cam` (position, look_at, up, fov) over `base`, validated.
CameraDesc parseCameraFields(const JsonObject& cam, CameraDesc base);

}  // namespace vkm
