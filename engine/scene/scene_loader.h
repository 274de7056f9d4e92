#pragma once
#include <string>

#include "scene/scene_build.h"
#include "scene/scene_desc.h"
#include "scene/json_reader.h"
#include "scene/scene_overrides.h"

namespace vkm {

// Reading a scene is two steps, as pbrt-v4 does: describeScene parses and validates the JSON into
// a SceneDesc and reads no other file (meshes are MeshSources, a model file's camera and lights
// references); buildScene (scene_build.h) then reads those, loads the meshes, derives the SDF step
// scales and adds the lights' shapes. The functions below
// do both.

// Parses and validates a scene file, after the `--set` edits, and builds it. Throws Error(Input)
// naming the file, JSON pointer and reason.
SceneDesc loadScene(const std::string& path, const SceneOverrides& overrides = {});
// Same, from JSON text; `file` names it in messages.
SceneDesc parseScene(const std::string& text, const std::string& file);
SceneDesc sceneFromJson(const Json& root, const std::string& file);
// The parse alone: a description to build; it reads no file.
SceneDesc describeScene(const Json& root, const std::string& file);
// The scene `vkmarch render` draws without arguments (scenes/default.json, embedded).
SceneDesc defaultScene(const SceneOverrides& overrides = {});
// The scene file at `path`, or the default scene for an empty path.
SceneDesc loadSceneOrDefault(const std::string& path, const SceneOverrides& overrides = {});

// loadSceneOrDefault's two steps apart, for a caller with work to do in between (render makes the
// Vulkan device while the meshes load): the description reads the scene file alone (a model
// file's scene reads the model), finishScene builds it and frames a lone model's camera.
struct SceneDraft {
  SceneDesc scene;  // described, not built
  bool frameModel = false;
  SceneOverrides overrides;
};
SceneDraft describeSceneOrDefault(const std::string& path, const SceneOverrides& overrides = {});
SceneDesc finishScene(SceneDraft draft);

// A canonical text of the scene file (its JSON re-serialised, so whitespace does not matter), or
// of the built-in default scene for an empty path, with its edits: what persistent keys of a
// scene's results use.
std::string sceneIdentity(const std::string& path, const SceneOverrides& overrides = {});

}  // namespace vkm
