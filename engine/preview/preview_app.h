#pragma once
// `vkmarch preview`: a GLFW window showing the scene through the same engine and shaders as
// `vkmarch render`, a draft while the camera moves and progressive samples converging to the batch
// render when still, hot reload of the scene file.
#include <cstdint>
#include <string>

#include "scene/scene_overrides.h"
#include "vulkan/context.h"

namespace vkm {

struct PreviewOptions {
  std::string scene;              // empty: the built-in default scene
  SceneOverrides overrides;       // --set edits, applied at every (re)load
  uint32_t width = 0, height = 0; // window size; 0: the scene's, fitted into 960x540
  DeviceChoice device;
  int quality = 3;                // 1 draft, 2 sixteen samples, 3 the scene's samples, 4 four times those
  std::string preset;             // a quality preset (draft, preview, final, reference) applied to the scene
  bool showHelp = false;          // start with the help overlay shown (H toggles it)
  // Scripted runs: render `frames` frames then exit, writing what the window shows to `screenshot`.
  uint32_t frames = 0;
  std::string screenshot;
  std::string snapshot = "vkmarch-preview.png";  // where P writes the accumulated image (.png .exr ...)
  double orbitDegrees = 0;        // per frame, during the first `orbitFrames` frames
  uint32_t orbitFrames = 0;
  uint32_t resizeAtFrame = 0;     // resize the window to resizeWidth x resizeHeight at that frame
  uint32_t resizeWidth = 0, resizeHeight = 0;
};

// Runs until the window closes (or the scripted frames are done); returns the exit status.
int runPreview(const PreviewOptions& options);

}  // namespace vkm
