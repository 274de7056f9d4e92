// `vkmarch batch JOB.json`: every render and animation frame of a job on one device.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "batch/batch_runner.h"
#include "cli/device_option.h"
#include "cli/shard_option.h"
#include "io/progress.h"
#include "cli/commands.h"
#include "cli/number_checks.h"
#include "cli/stats_json.h"
#include "core/error.h"
#include "core/text.h"
#include "core/threads.h"
#include "io/atomic_file.h"
#include "io/contact_sheet.h"
#include "io/image_writer.h"
#include "io/video_writer.h"
#include "scene/quality_preset.h"

namespace vkm::cli {
namespace {

struct BatchCliOptions {
  std::string job;
  std::string shard;
  bool resume = false;
  double frameTimeout = 0;
  std::string summary;
  DeviceChoice device;
  ViewBatching viewBatching = ViewBatching::Auto;
  CacheOptions cache;
  uint32_t threads = 0;  // --threads
  std::string quality, precision;
  SettingChoice choice;  // --max-error / --budget-ms
  std::string contactSheet;  // --contact-sheet FILE
  std::string video;         // --video FILE.mp4
  double fps = 24;           // --fps
};

// --max-error / --budget-ms: one choice a scene file, from its trade table, for all of its
// frames. Returns the batch's precision (double if any choice needs it: one precision a batch).
Precision applyChoices(const BatchCliOptions& opt, JobDesc& job, Precision precision) {
  Context ctx(ContextOptions{opt.device, validationFromEnvironment()});
  std::map<std::string, TradePoint> picks;
  for (FrameTask& f : job.frames) {
    auto it = picks.find(f.source);
    if (it == picks.end()) {
      SettingChoice c = opt.choice;
      c.scenePath = f.source;
      SceneDesc probe = f.scene;
      RenderSettings settings;
      settings.precision = precision;
      TradePoint pick;
      chooseSetting(c, ctx, probe, settings, &pick);
      it = picks.emplace(f.source, pick).first;
    }
    RenderSettings settings;
    settings.precision = precision;
    applyTradePoint(it->second, f.scene, settings);
    if (settings.samplesPerPixel) f.scene.samplesPerPixel = settings.samplesPerPixel;
    if (settings.precision == Precision::Double) precision = Precision::Double;
  }
  return precision;
}

BatchOptions batchOptions(const BatchCliOptions& opt, Shard shard, Precision precision) {
  BatchOptions options;
  options.shard = shard;
  options.resume = opt.resume;
  options.viewBatching = opt.viewBatching;
  options.precision = precision;
  options.frameTimeoutSeconds = opt.frameTimeout;
  // A bar on a terminal; elsewhere (a log file, a scheduler's output) a line a frame.
  options.progress = [bar = Progress::bar("batch", Progress::stderrIsTerminal())](
                         uint64_t done, uint64_t total, const std::string& line) {
    if (bar)
      bar(done, total, line);
    else
      std::fprintf(stderr, "vkmarch: %s\n", line.c_str());
  };
  options.onFrameTimeout = [](const std::string& frame, double seconds) {
    std::fprintf(stderr, "\nvkmarch: error: %s ran past --frame-timeout %.3g s; stopping the batch\n", frame.c_str(),
                 seconds);
    std::fflush(stderr);
    std::_Exit(exitStatus(ErrorKind::Timeout));
  };
  options.context.device = opt.device;
  options.context.validation = validationFromEnvironment();
  return options;
}

// The contact sheet and the video of the frames, where asked for.
void writeFrameCollections(const BatchCliOptions& opt, const BatchResult& result) {
  if (!opt.contactSheet.empty()) {
    std::vector<std::pair<std::string, std::string>> images;
    for (const FrameRecord& f : result.frames) images.push_back({f.output, std::filesystem::path(f.output).filename().string()});
    writeContactSheet(opt.contactSheet, images);
    std::printf("wrote %s: %zu frames\n", opt.contactSheet.c_str(), images.size());
  }
  if (!opt.video.empty()) {
    std::vector<std::string> files;
    for (const FrameRecord& f : result.frames) files.push_back(f.output);
    writeVideo(opt.video, files, opt.fps);
    std::printf("wrote %s: %zu frames at %s fps\n", opt.video.c_str(), files.size(), formatNumber(opt.fps).c_str());
  }
}

void reportBatch(const BatchCliOptions& opt, const BatchOptions& options, const BatchResult& result) {
  double renderSeconds = 0;
  for (const FrameRecord& f : result.frames) renderSeconds += f.ms * 1e-3;
  std::printf("batch %s: shard %llu/%llu, %u frames rendered, %u already complete (resume), %u renderer(s), "
              "%u multi-view frame(s), %.2f s\n",
              opt.job.c_str(), static_cast<unsigned long long>(options.shard.index),
              static_cast<unsigned long long>(options.shard.count), result.rendered, result.skipped,
              result.renderers, result.batchedDispatches, result.seconds);
  std::printf("  %.1f images/s overall (encoding and writing included), %.1f images/s rendering alone\n",
              result.seconds > 0 ? result.rendered / result.seconds : 0.0,
              renderSeconds > 0 ? result.rendered / renderSeconds : 0.0);
  if (opt.summary.empty()) return;
  nlohmann::json frames = nlohmann::json::array();
  for (const FrameRecord& f : result.frames)
    frames.push_back({{"index", f.index}, {"output", f.output}, {"label", f.label}, {"skipped", f.skipped},
                      {"ms", f.ms}, {"rays", f.rays}, {"checksum", f.checksum}});
  writeStatsJson(opt.summary, {{"job", opt.job},
                               {"shard", {{"index", options.shard.index}, {"count", options.shard.count}}},
                               {"rendered", result.rendered},
                               {"skipped", result.skipped},
                               {"seconds", result.seconds},
                               {"frames", frames}});
}

int runBatchCommand(const BatchCliOptions& opt) {
  JobDesc job = loadJob(opt.job);
  opt.cache.apply();
  setThreadCount(opt.threads);
  Precision precision = opt.precision == "double" ? Precision::Double : Precision::Float;
  if (!opt.quality.empty()) {
    for (FrameTask& f : job.frames) {
      Precision p = applyQualityPreset(f.scene, *parseQualityPreset(opt.quality));
      if (opt.precision.empty()) precision = p;
    }
  }
  // The shard is read before any choice is measured: a bad --shard fails first.
  Shard shard = shardFromCommandLine(opt.shard);
  if (opt.choice.maxError >= 0 || opt.choice.budgetMs >= 0) precision = applyChoices(opt, job, precision);
  BatchOptions options = batchOptions(opt, shard, precision);
  if (!opt.summary.empty()) checkWritablePath(opt.summary);
  if (!opt.contactSheet.empty()) checkOutputPath(opt.contactSheet);
  if (!opt.video.empty()) checkVideoOutput(opt.video);
  BatchResult result = runBatch(job, options);
  writeFrameCollections(opt, result);
  reportBatch(opt, options, result);
  return validationExitCode(result.validationMessages);
}

}  // namespace

Command addBatchCommand(CLI::App& app) {
  auto opt = std::make_shared<BatchCliOptions>();
  CLI::App* sub = app.add_subcommand("batch", "render a job file: many scenes, views and animation frames");
  sub->add_option("job", opt->job, "job JSON file (see README.md, Batch rendering)")->required();
  sub->add_option("--shard", opt->shard,
                  "i/N: render every N-th frame from i (default: from SLURM_ARRAY_TASK_ID/COUNT or "
                  "JOB_COMPLETION_INDEX/VKMARCH_SHARD_COUNT, else all)");
  sub->add_flag("--resume", opt->resume, "skip frames whose output file is already complete");
  sub->add_option("--frame-timeout", opt->frameTimeout, "seconds a frame may take before the batch stops")
      ->check(finiteRange(0.0, 1e9));
  sub->add_option("--summary", opt->summary, "write a JSON summary (per frame: output, ms, rays, checksum)");
  sub->add_option("--contact-sheet", opt->contactSheet,
                  "also write the frames (this shard's) as thumbnails labelled with their file names on one image");
  sub->add_option("--video", opt->video,
                  "also encode the frames (this shard's, in job order) as an H.264 video: .mp4, .mov or .mkv; "
                  "needs ffmpeg on PATH");
  sub->add_option("--fps", opt->fps, "frames a second of --video")->check(finiteRange(0.1, 1000.0))->capture_default_str();
  addDeviceOption(*sub, opt->device, "auto, cpu or a device index");
  sub->add_option_function<std::string>(
         "--view-batching",
         [opt](const std::string& v) {
           opt->viewBatching = v == "on" ? ViewBatching::On : v == "off" ? ViewBatching::Off : ViewBatching::Auto;
         },
         "small camera-only frames many to a frame: on, off, auto (on for GPUs, off for CPU devices)")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->default_str("auto");
  sub->add_option("--quality", opt->quality, "knob preset for every frame: draft, preview, final or reference")
      ->check(CLI::IsMember({"draft", "preview", "final", "reference"}));
  auto* maxError = sub->add_option("--max-error", opt->choice.maxError,
                                   "each scene with the fastest measured setting whose error (--metric) is at most this")
                       ->check(nonNegativeNumber());
  sub->add_option("--budget-ms", opt->choice.budgetMs, "each scene with the most accurate measured setting within this")
      ->check(nonNegativeNumber())
      ->excludes(maxError);
  sub->add_option("--metric", opt->choice.metric, "the error --max-error and --budget-ms go by")
      ->check(CLI::IsMember(errorMetricNames()))
      ->capture_default_str();
  sub->add_option("--precision", opt->precision, "float (default, or the preset's) or double")
      ->check(CLI::IsMember({"float", "double"}));
  opt->cache.add(*sub);
  addThreadsOption(*sub, opt->threads);
  return [opt] { return runBatchCommand(*opt); };
}

}  // namespace vkm::cli
