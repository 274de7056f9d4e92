#pragma once
// A model file rendered on its own (`vkmarch render model.glb`): the scene vkmarch wraps around it.
#include <string>

#include "scene/json_reader.h"

namespace vkm {

// The scene of a lone model as JSON, so `--set` edits it as any scene: the model as one mesh
// object, 1280 x 720 at 4 samples, a camera looking down at it from the front right (framed to
// the model's bounds after loading, unless edits set the camera), a key light from the upper left
// behind the camera, a weaker fill light from the right without shadows, and ambient light.
Json modelSceneJson(const std::string& modelPath);

}  // namespace vkm
