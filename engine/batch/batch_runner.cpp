#include "batch/batch_runner.h"

#include <OpenImageIO/imagebuf.h>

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
#include "io/image_writer.h"
#include "io/progress.h"
#include "render/renderer.h"
#include "scene/camera_relative.h"

namespace vkm {
namespace {

// A whole decimal integer, or nothing when it is not one or does not fit 64 bits.
std::optional<long long> parseInteger(const std::string& text) {
  if (text.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  long long n = std::strtoll(text.c_str(), &end, 10);
  if (*end || errno == ERANGE) return std::nullopt;
  return n;
}

std::optional<long long> envNumber(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  std::optional<long long> n = parseInteger(v);
  if (!n) fail(ErrorKind::Input, std::string(name) + "=" + v + ": expected an integer (64 bits)");
  return n;
}

Shard checkedShard(long long index, long long count, const std::string& source) {
  if (count < 1 || index < 0 || index >= count)
    fail(ErrorKind::Input, source + ": shard " + std::to_string(index) + " of " + std::to_string(count) +
                               " is out of range (need 0 <= i < N)");
  return {static_cast<uint64_t>(index), static_cast<uint64_t>(count)};
}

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

Shard shardFromEnvironment(const std::string& flag) {
  if (!flag.empty()) {
    size_t slash = flag.find('/');
    std::optional<long long> i = slash == std::string::npos ? std::nullopt : parseInteger(flag.substr(0, slash));
    std::optional<long long> n = slash == std::string::npos ? std::nullopt : parseInteger(flag.substr(slash + 1));
    if (!i || !n) fail(ErrorKind::Input, "--shard " + flag + ": expected i/N (integers), e.g. 0/4");
    return checkedShard(*i, *n, "--shard " + flag);
  }
  if (auto id = envNumber("SLURM_ARRAY_TASK_ID")) {
    auto count = envNumber("SLURM_ARRAY_TASK_COUNT");
    if (!count) fail(ErrorKind::Input, "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
    long long min = envNumber("SLURM_ARRAY_TASK_MIN").value_or(0), index = 0;
    if (__builtin_sub_overflow(*id, min, &index)) index = -1;  // out of range either way
    return checkedShard(index, *count, "SLURM_ARRAY_TASK_ID");
  }
  if (auto index = envNumber("JOB_COMPLETION_INDEX")) {
    auto count = envNumber("VKMARCH_SHARD_COUNT");
    if (!count)
      fail(ErrorKind::Input, "JOB_COMPLETION_INDEX is set: set VKMARCH_SHARD_COUNT to the Job's completions too");
    return checkedShard(*index, *count, "JOB_COMPLETION_INDEX");
  }
  return {};
}

bool outputComplete(const std::string& path, uint32_t width, uint32_t height) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  OIIO::ImageBuf image(path);
  return image.read(0, 0, true, OIIO::TypeDesc::FLOAT) && image.spec().width == int(width) &&
         image.spec().height == int(height);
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

BatchResult runBatch(const JobDesc& job, const BatchOptions& options) {
  Stopwatch total;
  BatchResult result;
  std::vector<const FrameTask*> mine;
  for (const FrameTask& t : job.frames)
    if (t.index % options.shard.count == options.shard.index) mine.push_back(&t);
  // Check every output path before any work, and before making any folder: first the formats and
  // that each missing folder can be made (its nearest existing ancestor is a writable folder),
  // then the folders, then every path as a whole.
  for (const FrameTask* t : mine) {
    checkOutputFormat(t->output);
    std::filesystem::path ancestor = std::filesystem::path(t->output).parent_path();
    std::error_code ec;
    while (!ancestor.empty() && !std::filesystem::exists(ancestor, ec)) ancestor = ancestor.parent_path();
    checkWritablePath((ancestor.empty() ? std::filesystem::path(".") : ancestor) / "x");
  }
  for (const FrameTask* t : mine) {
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

  Context ctx(options.context);
  bool batchViews = options.viewBatching == "on" || (options.viewBatching == "auto" && !ctx.info().isCpu());
  Watchdog watchdog(options.frameTimeoutSeconds, options.onFrameTimeout);
  Writer writer;
  Progress progress("batch", mine.size(), options.progress);
  bool bar = options.progress && Progress::stderrIsTerminal();
  std::unique_ptr<Renderer> renderer, viewRenderer;
  int viewGroup = -1;
  uint32_t viewCapacity = 0;
  RenderSettings base;
  base.precision = options.precision;
  // A frame's settings: its precision (else the batch's), AOVs, alpha. Renderers are reused only
  // for frames of equal settings (the key).
  auto settingsOf = [&](const FrameTask& t) {
    RenderSettings s = base;
    if (t.precision) s.precision = *t.precision;
    std::vector<AovKind> kinds = aovKinds(t);
    bool steps = std::find(kinds.begin(), kinds.end(), AovKind::Steps) != kinds.end();
    s.sdfStats = steps && !t.scene.sdfObjects.empty();
    s.aovs = t.alpha || std::any_of(kinds.begin(), kinds.end(), [](AovKind k) { return k != AovKind::Steps; });
    s.transparentBackground = t.alpha;
    return s;
  };
  auto settingsKey = [](const RenderSettings& s) {
    return std::to_string(int(s.precision)) + (s.sdfStats ? "s" : "") + (s.aovs ? "a" : "") + (s.transparentBackground ? "t" : "");
  };
  std::string rendererKey, viewKey;
  size_t done = 0;
  for (size_t ti = 0; ti < mine.size(); ++ti) {
    const FrameTask* t = mine[ti];
    RenderSettings settings = settingsOf(*t);
    std::string key = t->source + "\n" + settingsKey(settings);
    FrameRecord record{t->index, t->output, t->label, false, 0, 0, ""};
    // Small frames of one camera-only animation: up to a megapixel of views in one frame.
    uint64_t pixels = uint64_t(t->scene.width) * t->scene.height;
    uint32_t capacity = static_cast<uint32_t>(std::clamp<uint64_t>((1u << 20) / std::max<uint64_t>(pixels, 1), 1, 256));
    if (batchViews && t->views >= 0 && pixels <= 256 * 256 && capacity > 1 &&
        !(options.resume && outputComplete(t->output, t->scene.width, t->scene.height))) {
      std::vector<const FrameTask*> group{t};
      // One frame's views share one camera-relative origin (renderOrigin).
      while (group.size() < capacity && ti + 1 < mine.size() && mine[ti + 1]->views == t->views &&
             settingsKey(settingsOf(*mine[ti + 1])) == settingsKey(settings) &&
             renderOrigin(mine[ti + 1]->scene.camera.position) == renderOrigin(t->scene.camera.position) &&
             !(options.resume && outputComplete(mine[ti + 1]->output, mine[ti + 1]->scene.width, mine[ti + 1]->scene.height)))
        group.push_back(mine[++ti]);
      watchdog.start(t->label + " and " + std::to_string(group.size() - 1) + " more views");
      Stopwatch watch;
      if (!viewRenderer || viewGroup != t->views || viewCapacity != capacity || viewKey != key ||
          !viewRenderer->update(t->scene)) {
        RenderSettings multi = settings;
        multi.views = capacity;
        viewRenderer = std::make_unique<Renderer>(ctx, t->scene, multi);
        viewGroup = t->views;
        viewCapacity = capacity;
        viewKey = key;
        ++result.renderers;
      }
      std::vector<CameraDesc> cameras;
      for (const FrameTask* g : group) cameras.push_back(g->scene.camera);
      FrameStats stats;
      std::vector<RenderedImage> images = viewRenderer->renderViews(cameras, &stats);
      watchdog.finish();
      double ms = watch.ms() / double(group.size());
      for (size_t g = 0; g < group.size(); ++g) {
        result.frames.push_back({group[g]->index, group[g]->output, group[g]->label, false, ms,
                                 stats.rays() / group.size(), ""});
        writer.push(*group[g], std::move(images[g]), result.frames.size() - 1);
        ++result.rendered;
      }
      ++result.batchedDispatches;
      done += group.size();
      if (!bar)
        std::fprintf(stderr, "vkmarch: %s .. %s: %zu views in one frame (%.0f ms)\n", group.front()->label.c_str(),
                     group.back()->label.c_str(), group.size(), watch.ms());
      progress.update(done);
      continue;
    }
    if (options.resume && outputComplete(t->output, t->scene.width, t->scene.height)) {
      record.skipped = true;
      record.checksum = fileChecksum(t->output);
      ++result.skipped;
    } else {
      watchdog.start(t->label + " (" + t->output + ")");
      Stopwatch watch;
      // Reuse the renderer when the scene keeps its shape; only what changed is uploaded.
      if (!renderer || rendererKey != key || !renderer->update(t->scene)) {
        renderer = std::make_unique<Renderer>(ctx, t->scene, settings);
        rendererKey = key;
        ++result.renderers;
      }
      FrameStats stats;
      RenderedImage image = renderer->render(&stats);
      watchdog.finish();
      record.ms = watch.ms();
      record.rays = stats.rays();
      writer.push(*t, std::move(image), result.frames.size());
      ++result.rendered;
      if (!bar)
        std::fprintf(stderr, "vkmarch: %s -> %s (%.0f ms)\n", t->label.c_str(), t->output.c_str(), record.ms);
    }
    result.frames.push_back(record);
    progress.update(++done);
  }
  writer.close();
  progress.finish();
  for (auto [i, sum] : writer.checksums()) result.frames[i].checksum = sum;
  result.seconds = total.ms() * 1e-3;
  result.validationMessages = ctx.validationMessages();
  return result;
}

}  // namespace vkm
