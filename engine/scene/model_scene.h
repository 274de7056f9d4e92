#pragma once
// A model file rendered on its own (`vkmarch render model.glb`): the scene vkmarch wraps around it.
#include <string>

#include "scene/json_reader.h"

namespace vkm {

// The scene of a lone model as JSON, so `--set` edits it as any scene: the model as one mesh
// object, 1280 x 720 at 4 samples, a camera looking down at it from the front right (framed to
// the model's bounds after loading, unless edits set the camera), a key light from the upper left
// behind the camera, a weaker fill light from the right without shadows, and ambient light.
// A file that holds cameras or lights (glTF, Collada, FBX, ...) brings its own: its first camera
// (not framed) and all its lights replace the defaults.
Json modelSceneJson(const std::string& modelPath);
// Whether that scene's camera is the file's own (so it is not framed).
bool modelSceneHasCamera(const Json& scene);

}  // namespace vkm
