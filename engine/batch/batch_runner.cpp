#include "batch/batch_runner.h"


#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "core/error.h"
#include "core/text.h"
#include "core/threads.h"
#include "core/timer.h"
#include "io/aov_output.h"
#include "io/atomic_file.h"
#include "io/image_library.h"
#include "io/image_reader.h"
#include "io/image_writer.h"
#include "render/renderer.h"
#include "scene/camera_relative.h"

namespace vkm {
namespace {

// The watchdog: a frame past its deadline cannot be interrupted on a software device (there is
// no lost-device report for a runaway shader), so the process ends (BatchOptions::onFrameTimeout). Outputs are
// atomic: nothing partial is left under a final name.
class Watchdog {
 public:
  Watchdog(double seconds, std::function<void(const std::string&, double)> onTimeout)
      : seconds_(seconds), onTimeout_(std::move(onTimeout)) {
    if (seconds_ > 0) thread_ = std::thread([this] { watch(); });
  }
  ~Watchdog() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  void start(const std::string& label) {
    std::lock_guard lock(mutex_);
    label_ = label;
    deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds_));
    armed_ = true;
    wake_.notify_all();
  }
  void finish() {
    std::lock_guard lock(mutex_);
    armed_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  void watch() {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      if (armed_ && Clock::now() >= deadline_) {
        if (onTimeout_) onTimeout_(label_, seconds_);
        std::_Exit(exitStatus(ErrorKind::Timeout));
      }
      wake_.wait_for(lock, std::chrono::milliseconds(50));
    }
  }
  double seconds_;
  std::function<void(const std::string&, double)> onTimeout_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false, armed_ = false;
  std::string label_;
  Clock::time_point deadline_{};
};

std::vector<AovKind> aovKinds(const FrameTask& t) {
  std::vector<AovKind> kinds;
  for (const std::string& name : t.aovs) kinds.push_back(aovKind(name));
  return kinds;
}

bool isExr(const std::string& path) { return lowerExtension(path) == ".exr"; }

// A frame's files: the image (its AOVs as layers of an .exr, else files beside it, as render
// writes them) with what made it: software, scene, job entry, settings. The date stays the
// library's, so PNG frames of the same job are byte-identical wherever they render.
void writeFrame(const FrameTask& t, const RenderedImage& image) {
  ImageMetadata m;
  Precision precision = t.precision.value_or(Precision::Float);
  m.text = {{"Software", std::string("vkmarch ") + VKMARCH_VERSION},
            {"vkmarch:scene", t.source},
            {"vkmarch:frame", t.label},
            {"vkmarch:settings", std::string(precision == Precision::Double ? "double" : "float") + ", " +
                                     std::to_string(t.scene.samplesPerPixel) + " spp, " + std::to_string(image.width) +
                                     "x" + std::to_string(image.height) + ", max depth " +
                                     std::to_string(t.scene.quality.maxDepth) + ", seed " + std::to_string(t.scene.quality.seed)}};
  ImageFormat format;
  format.alpha = t.alpha;
  std::vector<AovKind> kinds = aovKinds(t);
  std::vector<ImageLayer> layers;
  if (isExr(t.output)) layers = aovLayers(image, kinds);
  writeImage(t.output, image, m, format, layers);
  if (!isExr(t.output))
    for (AovKind k : kinds) writeAovImage(aovImagePath(t.output, k), image, k, m);
}

// Encodes and writes finished frames on a few threads while the next ones render; a bounded
// number of images wait.
class Writer {
 public:
  Writer() {
    unsigned n = std::clamp(threadCount(), 1u, 4u);
    for (unsigned i = 0; i < n; ++i) threads_.emplace_back([this] { run(); });
  }
  // Joins the threads; a failure not yet reported by push or close is dropped here (a destructor
  // must not throw: it runs while another error unwinds the batch).
  ~Writer() {
    try {
      close();
    } catch (...) {
    }
  }
  void push(const FrameTask& task, RenderedImage image, size_t record) {
    std::unique_lock lock(mutex_);
    room_.wait(lock, [&] { return queue_.size() < kMaxWaiting || error_; });
    if (error_) std::rethrow_exception(error_);
    queue_.push_back({&task, std::move(image), record});
    ready_.notify_all();
  }
  // Waits for every write; rethrows the first failure.
  void close() {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
    }
    ready_.notify_all();
    for (std::thread& t : threads_)
      if (t.joinable()) t.join();
    if (error_) {
      auto e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
  }
  std::vector<std::pair<size_t, std::string>> checksums() {
    std::lock_guard lock(mutex_);
    return checksums_;
  }

 private:
  struct Item {
    const FrameTask* task;
    RenderedImage image;
    size_t record;
  };
  void run() {
    for (;;) {
      Item item;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [&] { return !queue_.empty() || closing_; });
        if (queue_.empty()) return;
        item = std::move(queue_.front());
        queue_.pop_front();
        room_.notify_all();
      }
      try {
        writeFrame(*item.task, item.image);
        std::string sum = fileChecksum(item.task->output);
        std::lock_guard lock(mutex_);
        checksums_.push_back({item.record, sum});
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!error_) error_ = std::current_exception();
        room_.notify_all();
        return;
      }
    }
  }
  std::mutex mutex_;
  std::condition_variable ready_, room_;
  std::deque<Item> queue_;
  bool closing_ = false;
  std::exception_ptr error_;
  std::vector<std::pair<size_t, std::string>> checksums_;
  static constexpr size_t kMaxWaiting = 64;
  std::vector<std::thread> threads_;
};

}  // namespace

bool outputComplete(const std::string& path, uint32_t width, uint32_t height) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  FloatImage image;
  return imageLibrary().readLinear(path, {}, {kMaxImageSide, kMaxImageBytes}, image).empty() &&
         image.width == int(width) && image.height == int(height);
}

std::string fileChecksum(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  uint64_t hash = 1469598103934665603ull;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) hash = (hash ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ull;
    if (!in) break;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

namespace {

// Every output path checked before any work, and before making any folder: first the formats and
// that each missing folder can be made (its nearest existing ancestor is a writable folder), then
// the folders, then every path as a whole.
void checkOutputs(const std::vector<const FrameTask*>& frames) {
  for (const FrameTask* t : frames) {
    checkOutputFormat(t->output);
    std::filesystem::path ancestor = std::filesystem::path(t->output).parent_path();
    std::error_code ec;
    while (!ancestor.empty() && !std::filesystem::exists(ancestor, ec)) ancestor = ancestor.parent_path();
    checkWritablePath((ancestor.empty() ? std::filesystem::path(".") : ancestor) / "x");
  }
  for (const FrameTask* t : frames) {
    std::filesystem::path parent = std::filesystem::path(t->output).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    checkOutputPath(t->output);
    ImageFormat format;
    format.alpha = t->alpha;
    checkImageFormat(t->output, format);
    if (!isExr(t->output))
      for (AovKind k : aovKinds(*t)) checkOutputPath(aovImagePath(t->output, k));
  }
}

// A frame's settings: its precision (else the batch's), AOVs, alpha.
RenderSettings frameSettings(const FrameTask& t, Precision batchPrecision) {
  RenderSettings s;
  s.precision = t.precision ? *t.precision : batchPrecision;
  std::vector<AovKind> kinds = aovKinds(t);
  bool steps = std::find(kinds.begin(), kinds.end(), AovKind::Steps) != kinds.end();
  s.sdfStats = steps && !t.scene.sdfObjects.empty();
  s.aovs = t.alpha || std::any_of(kinds.begin(), kinds.end(), [](AovKind k) { return k != AovKind::Steps; });
  s.transparentBackground = t.alpha;
  return s;
}

// Renderers are reused only for frames of equal settings: this key.
std::string settingsKey(const RenderSettings& s) {
  return std::to_string(int(s.precision)) + (s.sdfStats ? "s" : "") + (s.aovs ? "a" : "") +
         (s.transparentBackground ? "t" : "");
}

// One shard's frames in order, a renderer kept while the scene keeps its shape, small camera-only
// frames of one animation rendered many to a frame, images written behind the rendering.
class BatchRun {
 public:
  BatchRun(std::vector<const FrameTask*> frames, const BatchOptions& options)
      : frames_(std::move(frames)),
        options_(options),
        ctx_(options.context),
        batchViews_(options.viewBatching == ViewBatching::On ||
                    (options.viewBatching == ViewBatching::Auto && !ctx_.info().isCpu())),
        watchdog_(options.frameTimeoutSeconds, options.onFrameTimeout) {
    // Where the frames' writer needs it (PNG and PFM do not). The first frame's set-up waits for
    // it: a dlopen holds the loader's TLS lock throughout, so the threads that set-up starts wait;
    // a batch pays that once.
    if (std::any_of(frames_.begin(), frames_.end(), [](const FrameTask* f) { return writerNeedsImageLibrary(f->output); }))
      startLoadingImageLibrary();
  }

  BatchResult run() {
    Stopwatch total;
    for (size_t ti = 0; ti < frames_.size();) {
      std::optional<size_t> next = renderViewGroup(ti);
      ti = next ? *next : renderFrame(ti);
    }
    writer_.close();
    for (auto [i, sum] : writer_.checksums()) result_.frames[i].checksum = sum;
    result_.seconds = total.ms() * 1e-3;
    result_.validationMessages = ctx_.validationMessages();
    return std::move(result_);
  }

 private:
  bool complete(const FrameTask& t) const {
    return options_.resume && outputComplete(t.output, t.scene.width, t.scene.height);
  }
  std::string keyOf(const FrameTask& t) const { return t.source + "\n" + settingsKey(frameSettings(t, options_.precision)); }
  void report(const std::string& line) {
    if (options_.progress) options_.progress(result_.frames.size(), frames_.size(), line);
  }

  // Small frames of one camera-only animation: up to a megapixel of views in one frame. Renders
  // the group starting at `ti` and returns the position after it, or nothing when `ti` starts none.
  std::optional<size_t> renderViewGroup(size_t ti) {
    const FrameTask* t = frames_[ti];
    uint64_t pixels = uint64_t(t->scene.width) * t->scene.height;
    auto capacity = static_cast<uint32_t>(std::clamp<uint64_t>((1u << 20) / std::max<uint64_t>(pixels, 1), 1, 256));
    if (!batchViews_ || t->views < 0 || pixels > 256 * 256 || capacity <= 1 || complete(*t)) return std::nullopt;
    std::string key = keyOf(*t);
    std::string settings = settingsKey(frameSettings(*t, options_.precision));
    std::vector<const FrameTask*> group{t};
    // One frame's views share one camera-relative origin (renderOrigin).
    for (size_t n = ti + 1; group.size() < capacity && n < frames_.size(); ++n) {
      const FrameTask* f = frames_[n];
      if (f->views != t->views || settingsKey(frameSettings(*f, options_.precision)) != settings ||
          renderOrigin(f->scene.camera.position) != renderOrigin(t->scene.camera.position) || complete(*f))
        break;
      group.push_back(f);
    }
    watchdog_.start(t->label + " and " + std::to_string(group.size() - 1) + " more views");
    Stopwatch watch;
    if (!viewRenderer_ || viewGroup_ != t->views || viewCapacity_ != capacity || viewKey_ != key ||
        !viewRenderer_->update(t->scene)) {
      RenderSettings multi = frameSettings(*t, options_.precision);
      multi.views = capacity;
      viewRenderer_ = std::make_unique<Renderer>(ctx_, t->scene, multi);
      viewGroup_ = t->views;
      viewCapacity_ = capacity;
      viewKey_ = key;
      ++result_.renderers;
    }
    std::vector<CameraDesc> cameras;
    for (const FrameTask* g : group) cameras.push_back(g->scene.camera);
    FrameStats stats;
    std::vector<RenderedImage> images = viewRenderer_->renderViews(cameras, &stats);
    watchdog_.finish();
    double ms = watch.ms() / double(group.size());
    for (size_t g = 0; g < group.size(); ++g) {
      result_.frames.push_back(
          {group[g]->index, group[g]->output, group[g]->label, false, ms, stats.rays() / group.size(), ""});
      writer_.push(*group[g], std::move(images[g]), result_.frames.size() - 1);
      ++result_.rendered;
    }
    ++result_.batchedDispatches;
    char line[64];
    std::snprintf(line, sizeof line, ": %zu views in one frame (%.0f ms)", group.size(), watch.ms());
    report(group.front()->label + " .. " + group.back()->label + line);
    return ti + group.size();
  }

  // One frame (or its resumed output); returns the next frame's position.
  size_t renderFrame(size_t ti) {
    const FrameTask* t = frames_[ti];
    FrameRecord record{t->index, t->output, t->label, false, 0, 0, ""};
    std::string line;
    if (complete(*t)) {
      record.skipped = true;
      record.checksum = fileChecksum(t->output);
      ++result_.skipped;
      line = t->label + ": already complete";
    } else {
      watchdog_.start(t->label + " (" + t->output + ")");
      Stopwatch watch;
      // Reuse the renderer when the scene keeps its shape; only what changed is uploaded.
      std::string key = keyOf(*t);
      if (!renderer_ || rendererKey_ != key || !renderer_->update(t->scene)) {
        renderer_ = std::make_unique<Renderer>(ctx_, t->scene, frameSettings(*t, options_.precision));
        rendererKey_ = key;
        ++result_.renderers;
      }
      FrameStats stats;
      RenderedImage image = renderer_->render(&stats);
      watchdog_.finish();
      record.ms = watch.ms();
      record.rays = stats.rays();
      writer_.push(*t, std::move(image), result_.frames.size());
      ++result_.rendered;
      char ms[32];
      std::snprintf(ms, sizeof ms, " (%.0f ms)", record.ms);
      line = t->label + " -> " + t->output + ms;
    }
    result_.frames.push_back(record);
    report(line);
    return ti + 1;
  }

  std::vector<const FrameTask*> frames_;
  const BatchOptions& options_;
  Context ctx_;
  bool batchViews_;
  Watchdog watchdog_;
  Writer writer_;
  BatchResult result_;
  std::unique_ptr<Renderer> renderer_, viewRenderer_;
  std::string rendererKey_, viewKey_;
  int viewGroup_ = -1;
  uint32_t viewCapacity_ = 0;
};

}  // namespace

BatchResult runBatch(const JobDesc& job, const BatchOptions& options) {
  std::vector<const FrameTask*> mine;
  for (const FrameTask& t : job.frames)
    if (t.index % options.shard.count == options.shard.index) mine.push_back(&t);
  checkOutputs(mine);
  return BatchRun(std::move(mine), options).run();
}

}  // namespace vkm
