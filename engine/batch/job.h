#pragma once
// Batch jobs: a JSON file of renders (a scene, overrides, an output) and animations (a scene, a
// frame range, an output pattern such as frames/shot_%04d.exr, keyframes for the camera, lights
// and objects). A job expands to a flat list of frames, each a complete scene description.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/features.h"
#include "scene/scene_desc.h"

namespace vkm {

// Limits checked while a job is read, before any frame is expanded.
inline constexpr int64_t kMaxFrameNumber = 1000000000000000;  // |frame| <= 1e15: exact as a double
inline constexpr int64_t kMaxAnimationFrames = 1000000;       // frames in one animation
inline constexpr size_t kMaxJobFrames = 1000000;              // frames in a whole job

struct FrameTask {
  uint32_t index;       // position in the job's frame list (shards pick by it)
  std::string output;   // resolved path
  std::string label;    // e.g. "renders/2" or "animations/0 frame 17"
  std::string source;   // the scene file it came from (renderers are reused per source)
  SceneDesc scene;      // with the job's overrides and this frame's interpolated values
  int views = -1;       // >= 0: frames of this group differ only in the camera (multi-view batches)
  // How it renders and what it writes besides colour (a render's or animation's `precision`,
  // `quality`, `aov`, `alpha`; `precision` unset: the batch's).
  std::optional<Precision> precision;
  std::vector<std::string> aovs;  // io/aov_output.h names
  bool alpha = false;
};

struct JobDesc {
  std::string file;
  std::vector<FrameTask> frames;
};

// Parses, validates and expands a job file; errors name the job file and the JSON path.
JobDesc loadJob(const std::string& path);
JobDesc parseJob(const std::string& text, const std::string& file);

// "frames/shot_%04d.exr" with 7 -> "frames/shot_0007.exr"; throws on a pattern without a
// frame number (reported at `where`).
std::string formatFramePath(const std::string& pattern, int64_t frame, const std::string& file, const std::string& where);

}  // namespace vkm
