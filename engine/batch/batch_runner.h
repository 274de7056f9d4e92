#pragma once
// Runs a job's frames on one device: one renderer per scene shape, reused across frames (only
// changed buffers are uploaded, the pipeline is kept); frame k is encoded and written on a writer
// thread while frame k+1 renders; outputs are written atomically, so an interrupted batch loses
// at most the frames in flight and `resume` skips every frame whose output is complete.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "batch/job.h"
#include "scene/features.h"
#include "vulkan/context.h"

namespace vkm {

struct Shard {
  uint64_t index = 0, count = 1;  // frames whose index % count == index (64 bits: counts are user numbers)
};

// Small camera-only frames many to a frame (tiles of one image), or one frame a dispatch; Auto: on
// for GPUs, off for CPU devices, where encoding dominates and one dispatch a frame measured faster.
enum class ViewBatching { Auto, On, Off };

struct BatchOptions {
  Shard shard;
  bool resume = false;
  double frameTimeoutSeconds = 0;  // 0: none
  // Called from the watchdog's thread with what ran past the timeout ("/renders/0 (out.png)"); a
  // frame on a software device cannot be interrupted, so it must end the process (the CLI prints
  // the error and exits with ErrorKind::Timeout's status). Empty: the process exits with that
  // status, saying nothing.
  std::function<void(const std::string& frame, double seconds)> onFrameTimeout;
  std::string summaryPath;         // per-frame summary JSON; empty: none
  // Told after each frame (or group of views): frames done of the shard's, and what happened
  // ("f_003 -> out/f_003.png (41 ms)", "f_001: already complete"). The CLI draws a bar or prints
  // the line. Empty: silent.
  std::function<void(uint64_t done, uint64_t total, const std::string& line)> progress;
  ViewBatching viewBatching = ViewBatching::Auto;
  Precision precision = Precision::Float;
  ContextOptions context;
};

struct FrameRecord {
  uint32_t index;
  std::string output;
  std::string label;
  bool skipped;                    // resumed: the output was already complete
  double ms;                       // render + readback
  uint64_t rays;
  std::string checksum;            // FNV-1a 64 of the file's bytes, hex
};

struct BatchResult {
  std::vector<FrameRecord> frames;
  uint32_t rendered = 0, skipped = 0, renderers = 0;
  uint32_t batchedDispatches = 0;  // multi-view frames
  double seconds = 0;
  uint64_t validationMessages = 0;  // from the Vulkan validation layer, when it is on
};

BatchResult runBatch(const JobDesc& job, const BatchOptions& options);

// True when `path` holds a complete width x height image that OpenImageIO reads to the end (an
// earlier render of another size is not the frame).
bool outputComplete(const std::string& path, uint32_t width, uint32_t height);
std::string fileChecksum(const std::string& path);

}  // namespace vkm
