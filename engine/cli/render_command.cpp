#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>

#include "cli/commands.h"
#include "cli/number_checks.h"
#include "cli/stats_json.h"
#include "core/error.h"
#include "core/timer.h"
#include "io/aov_output.h"
#include "io/atomic_file.h"
#include "io/image_library.h"
#include "io/image_writer.h"
#include "io/step_heat_map.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace vkm::cli {
namespace {

struct RenderOptions {
  std::string scene;
  std::string output = "vkmarch.png";
  std::string stats;
  std::vector<std::string> aov;  // --aov depth,normal,...: auxiliary outputs (io/aov_output.h)
  std::string aovOutput;         // the steps heat map's path (default: OUTPUT's name with _steps.png)
  ImageFormat format;            // --exposure, --alpha, --half, --bits
  std::vector<uint32_t> crop;    // --crop x0,y0,x1,y1
  double maxError = -1;   // >= 0: the fastest measured setting with `metric` at most this
  double budgetMs = -1;   // >= 0: the most accurate measured setting within this many ms
  std::string metric = "rmse";
  bool reproducible = false;  // --reproducible: a fixed DateTime and no render time: identical renders, identical files
  CommonOptions common;
};

// What the image records of its making: software, scene and its edits, settings, device, time
// taken (not with --reproducible), and the camera (EXR matrices; the NDC matrix's near and far
// planes at 0.01 and 1e4).
ImageMetadata renderMetadata(const RenderOptions& opt, const SceneOverrides& overrides, const SceneDesc& scene,
                             const Renderer& renderer, const RenderSettings& settings, const Context& ctx,
                             double renderMs) {
  const QualityDesc& q = scene.quality;
  auto num = [](double v) { return formatNumber(v); };
  std::string settingsText = std::string(settings.precision == Precision::Double ? "double" : "float") + ", " +
                             std::to_string(renderer.samplesPerPixel()) + " spp, " + std::to_string(renderer.width()) +
                             "x" + std::to_string(renderer.height()) + ", max depth " + std::to_string(q.maxDepth) +
                             ", min contribution " + num(q.minContribution) + ", seed " + std::to_string(q.seed) +
                             ", shader " + (settings.uberShader ? "uber" : "specialized");
  if (!scene.sdfObjects.empty())
    settingsText += ", sdf steps " + std::to_string(q.sdfMaxSteps) + ", sdf threshold " + num(q.sdfThreshold);
  if (q.aaThreshold > 0) settingsText += ", aa threshold " + num(q.aaThreshold) + " (+" + std::to_string(q.aaSamples) + ")";
  ImageMetadata m;
  m.date = opt.reproducible ? DateStamp::Fixed : DateStamp::Now;
  m.text = {{"Software", std::string("vkmarch ") + VKMARCH_VERSION},
            {"vkmarch:scene", opt.scene.empty() ? std::string("<built-in default scene>") : opt.scene},
            {"vkmarch:settings", settingsText},
            {"vkmarch:features", renderer.setupStats().features},
            {"vkmarch:device", ctx.info().name},
            {"vkmarch:driver", ctx.info().driverInfo}};
  if (!opt.reproducible) m.text.push_back({"vkmarch:render_ms", num(std::round(renderMs * 10) / 10)});
  if (opt.format.exposure != 0) m.text.push_back({"vkmarch:exposure", num(opt.format.exposure) + " stops"});
  if (!overrides.empty()) m.text.push_back({"vkmarch:set", overridesAsArguments(overrides)});
  const CameraDesc& c = scene.camera;
  glm::dmat4 view = glm::lookAt(c.position, c.lookAt, c.up);
  double aspect = double(renderer.width()) / double(renderer.height());
  m.worldToCamera = glm::mat4(view);
  m.worldToNdc = glm::mat4(glm::perspective(glm::radians(c.fovY), aspect, 0.01, 1e4) * view);
  if (settings.crop.active()) {
    m.originX = int(settings.crop.x0);
    m.originY = int(settings.crop.y0);
    m.fullWidth = int(renderer.width());
    m.fullHeight = int(renderer.height());
    m.text.push_back({"vkmarch:crop", std::to_string(settings.crop.x0) + "," + std::to_string(settings.crop.y0) + "," +
                                          std::to_string(settings.crop.x1) + "," + std::to_string(settings.crop.y1) +
                                          " of " + std::to_string(renderer.width()) + "x" + std::to_string(renderer.height())});
  }
  return m;
}

std::string stepImagePath(const RenderOptions& opt) {
  if (!opt.aovOutput.empty()) return opt.aovOutput;
  std::filesystem::path out(opt.output);
  return (out.parent_path() / (out.stem().string() + "_steps.png")).string();
}

bool isExr(const std::string& path) { return lowerExtension(path) == ".exr"; }

std::vector<AovKind> aovKinds(const RenderOptions& opt) {
  std::vector<AovKind> kinds;
  for (const std::string& name : opt.aov) {
    AovKind k = aovKind(name);  // CLI11 has checked the name
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
  }
  return kinds;
}

// The files the AOVs go to besides the colour image: the steps heat map, and for outputs other
// than EXR (whose layers hold them) one file each.
std::vector<std::pair<AovKind, std::string>> aovFiles(const RenderOptions& opt) {
  std::vector<std::pair<AovKind, std::string>> files;
  for (AovKind k : aovKinds(opt)) {
    if (k == AovKind::Steps) files.push_back({k, stepImagePath(opt)});
    else if (!isExr(opt.output)) files.push_back({k, aovImagePath(opt.output, k)});
  }
  return files;
}

// Begins loading the image library where an output needs it (not PNG or PFM; the steps heat map's
// colours and text do), to run beside the frame's JIT and dispatch. Call it once the renderer is
// built, not before: a dlopen holds the loader's TLS lock throughout, and every thread the set-up
// starts (the pipeline's, TBB's) would wait for it.
void startImageLibraryForOutputs(const RenderOptions& opt) {
  bool needed = writerNeedsImageLibrary(opt.output);
  for (const auto& [kind, path] : aovFiles(opt)) needed = needed || kind == AovKind::Steps || writerNeedsImageLibrary(path);
  if (needed) startLoadingImageLibrary();
}

// Everything that can be checked before any work is checked first: no file is left behind. No
// file is written twice, and no input is overwritten.
void checkRenderOutputs(const RenderOptions& opt, bool steps) {
  checkOutputPath(opt.output);
  if (auto problem = imageFormatProblem(opt.output, opt.format))  // named by its option
    fail(ErrorKind::Input, opt.output + ": --" + problem->field + (problem->field == "bits" ? " " + problem->value : "") +
                               ": " + problem->reason);
  if (!opt.stats.empty() && opt.stats != "-") checkStatsPath(opt.stats);
  if (!opt.aovOutput.empty() && !steps) fail(ErrorKind::Input, "--aov-output: names the steps image; add --aov steps");
  for (const auto& [kind, path] : aovFiles(opt)) checkOutputPath(path);
  std::vector<std::pair<std::string, std::string>> files{{"--output", opt.output}};
  if (!opt.stats.empty() && opt.stats != "-") files.push_back({"--stats", opt.stats});
  for (const auto& [kind, path] : aovFiles(opt))
    files.push_back({kind == AovKind::Steps ? "--aov-output" : std::string("--aov ") + aovName(kind), path});
  for (size_t i = 0; i < files.size(); ++i) {
    if (!opt.scene.empty() && fileIdentity(files[i].second) == fileIdentity(opt.scene))
      fail(ErrorKind::Input, files[i].second + ": " + files[i].first + " would overwrite the scene file");
    for (size_t j = 0; j < i; ++j)
      if (fileIdentity(files[i].second) == fileIdentity(files[j].second))
        fail(ErrorKind::Input, files[i].second + ": " + files[i].first + " and " + files[j].first + " name the same file");
  }
}

// The image, and the AOV files named apart from it (an EXR holds its AOVs as layers).
void writeOutputs(const RenderOptions& opt, const RenderedImage& image, const std::vector<AovKind>& kinds,
                  const ImageMetadata& metadata) {
  const bool quiet = opt.common.quiet;
  std::vector<ImageLayer> layers;
  if (isExr(opt.output)) layers = aovLayers(image, kinds);
  writeImage(opt.output, image, metadata, opt.format, layers);
  for (const auto& [kind, path] : aovFiles(opt)) {
    if (kind != AovKind::Steps) {
      writeAovImage(path, image, kind, metadata, opt.format.bits);
      if (!quiet) std::printf("wrote %s: %s\n", path.c_str(), aovName(kind));
      continue;
    }
    bool labelled = false;
    float top = writeStepImage(path, image, &labelled);
    if (quiet) continue;
    if (top > 0)
      std::printf("wrote %s: sphere-tracing steps per pixel, colour bar 0 to %g%s\n", path.c_str(), double(top),
                  labelled ? "" : " (no font found for the bar's numbers)");
    else
      std::printf("wrote %s: sphere-tracing steps per pixel (raw counts)\n", path.c_str());
  }
}

// What the frame's counters say went wrong (and was repaired) in its pixels.
void warnAboutFrame(const FrameStats& frame) {
  if (frame.nonFiniteSamples)
    std::fprintf(stderr, "vkmarch: warning: %llu sample(s) were NaN and were written as 0\n",
                 static_cast<unsigned long long>(frame.nonFiniteSamples));
  if (frame.sdfOvershoots)
    std::fprintf(stderr,
                 "vkmarch: warning: %llu SDF march step(s) crossed a surface: a shape's distance overestimates "
                 "(its step_scale is too large); lower step_scale or expect holes\n",
                 static_cast<unsigned long long>(frame.sdfOvershoots));
  if (frame.clampedSamples)
    std::fprintf(stderr,
                 "vkmarch: warning: %llu sample(s) or pixel sum(s) exceeded float's range and were clamped to its "
                 "largest value\n",
                 static_cast<unsigned long long>(frame.clampedSamples));
}

// The pixel samples of the one frame this render traces, which auto's vector width goes by; 0
// where it renders more (--max-error and --budget-ms measure settings first). Adaptive
// antialiasing's extra samples are not known before the frame.
uint64_t oneFramePixelSamples(const RenderOptions& opt, const SceneDesc& scene) {
  if (opt.maxError >= 0 || opt.budgetMs >= 0) return 0;
  uint64_t w = opt.common.width ? opt.common.width : scene.width;
  uint64_t h = opt.common.height ? opt.common.height : scene.height;
  const std::vector<uint32_t>& c = opt.crop;
  if (c.size() == 4 && c[0] < c[2] && c[1] < c[3]) {
    w = std::min<uint64_t>(w, c[2] - c[0]);
    h = std::min<uint64_t>(h, c[3] - c[1]);
  }
  uint64_t spp = opt.common.spp ? opt.common.spp : scene.samplesPerPixel;
  return std::max<uint64_t>(1, w * h * spp);
}

struct SceneAndDevice {
  SceneDesc scene;
  std::unique_ptr<Context> device;
  double loadMs;  // the scene's description and build
};

// The device is made on a thread of its own while the scene's meshes and textures load (its
// options, which set the environment lavapipe reads, on this thread first): neither needs the
// other (here the device takes 40-55 ms with lavapipe's driver alone opened, a mesh scene's load
// 28-63).
SceneAndDevice loadWithDevice(const RenderOptions& opt, const SceneOverrides& overrides) {
  Stopwatch loadWatch;
  SceneDraft draft = describeSceneOrDefault(opt.scene, overrides);
  ContextOptions contextOptions = opt.common.contextOptions(oneFramePixelSamples(opt, draft.scene));
  auto deviceTask = std::async(std::launch::async, [&contextOptions] { return std::make_unique<Context>(contextOptions); });
  SceneDesc scene = finishScene(std::move(draft));  // on a throw, the future waits for the device first
  opt.common.applyTo(scene);
  double loadMs = loadWatch.ms();
  return {std::move(scene), deviceTask.get(), loadMs};
}

int runRender(const RenderOptions& opt) {
  Stopwatch total;
  const bool quiet = opt.common.quiet;  // errors and warnings only
  std::vector<AovKind> kinds = aovKinds(opt);
  bool steps = std::find(kinds.begin(), kinds.end(), AovKind::Steps) != kinds.end();
  checkRenderOutputs(opt, steps);
  SceneOverrides overrides = opt.common.sceneOverrides();
  SceneAndDevice loaded = loadWithDevice(opt, overrides);
  SceneDesc& scene = loaded.scene;
  Context& ctx = *loaded.device;
  const double loadMs = loaded.loadMs;
  if (steps && scene.sdfObjects.empty())
    fail(ErrorKind::Input, scene.file + ": --aov steps: the scene has no SDF objects, so nothing is sphere-traced");

  RenderSettings settings = opt.common.renderSettings();
  // One frame: a cold packet shader's JIT would cost more than packets save.
  settings.packetsOnlyWhenCached = opt.common.meshPackets == "auto";
  nlohmann::json choice;
  if (opt.maxError >= 0 || opt.budgetMs >= 0)
    choice = chooseSetting({opt.scene, overrides, opt.maxError, opt.budgetMs, opt.metric}, ctx, scene, settings);
  // Step counts are a shader variant of their own: only when asked for.
  settings.sdfStats = !scene.sdfObjects.empty() && (!opt.stats.empty() || steps);
  // The other AOVs and the alpha channel: a variant of their own too.
  settings.aovs = opt.format.alpha || std::any_of(kinds.begin(), kinds.end(), [](AovKind k) { return k != AovKind::Steps; });
  settings.transparentBackground = opt.format.alpha;
  if (!opt.crop.empty()) settings.crop = {opt.crop[0], opt.crop[1], opt.crop[2], opt.crop[3]};
  Renderer renderer(ctx, scene, settings);
  double toFirstDispatchMs = total.ms();  // start-up: load, device, compile, pipeline, JIT, upload
  startImageLibraryForOutputs(opt);
  FrameStats frame;
  RenderedImage image = renderer.render(&frame);

  Stopwatch encodeWatch;
  ImageMetadata metadata = renderMetadata(opt, overrides, scene, renderer, settings, ctx, total.ms());
  if (!image.aovs.empty()) {
    std::string ids;
    for (size_t i = 0; i < image.idNames.size(); ++i) ids += (i ? ", " : "") + std::to_string(i + 1) + " " + image.idNames[i];
    metadata.text.push_back({"vkmarch:ids", ids.empty() ? "none" : ids});
  }
  writeOutputs(opt, image, kinds, metadata);
  double encodeMs = encodeWatch.ms();
  if (settings.sdfStats && !quiet)
    std::printf("sdf: %.1f steps per march (max %u), %llu marches, %llu at the step limit\n", frame.sdf.meanSteps(),
                frame.sdf.maxSteps, static_cast<unsigned long long>(frame.sdf.marches),
                static_cast<unsigned long long>(frame.sdf.stepLimitHits));
  warnAboutFrame(frame);
  if (!quiet)
    std::printf("wrote %s (%ux%u, %u spp, %s) in %.0f ms on %s\n", opt.output.c_str(), image.width, image.height,
              renderer.samplesPerPixel(), settings.precision == Precision::Double ? "double" : "float", total.ms(),
              ctx.info().name.c_str());
  if (!opt.stats.empty()) {
    RenderReport report{scene.file, ctx.info(), renderer.setupStats(), frame, renderer.width(), renderer.height(),
                        renderer.samplesPerPixel(), loadMs, encodeMs, total.ms(), toFirstDispatchMs, choice};
    writeStatsJson(opt.stats, renderStatsJson(report));
  }
  return validationExitCode(ctx);
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand("render", "render a scene to an image (the built-in default scene without one)");
  sub->add_option("scene", opt->scene, "scene JSON file (see scenes/README.md)");
  sub->add_option("-o,--output", opt->output, "output image: .exr .hdr .pfm (linear float) or .png .jpg (sRGB)")
      ->capture_default_str();
  sub->add_option("--stats", opt->stats, "write timings and ray counts as JSON to this file (- for stdout)");
  sub->add_flag("--reproducible", opt->reproducible,
                "identical renders write identical files: the image's DateTime is SOURCE_DATE_EPOCH's (else "
                "1970:01:01 00:00:00) and its metadata leaves out the render time");
  sub->add_option("--aov", opt->aov,
                  "auxiliary outputs, comma-separated: depth (distance along the camera ray), normal (world "
                  "space, facing the camera), albedo (base colour), position (world space), id (1 + the object's "
                  "index in /objects; 0 nothing), steps (sphere-tracing steps, SDF scenes). An .exr output holds "
                  "them as layers (depth.Z, normal.XYZ, ...); other formats get OUTPUT_<name>.<ext> beside it "
                  "(.png/.jpg: pictures of them). steps also writes a heat map, OUTPUT_steps.png")
      ->delimiter(',')
      ->check(CLI::IsMember(aovNames()));
  sub->add_option("--aov-output", opt->aovOutput,
                  "where --aov steps writes its heat map (default OUTPUT_steps.png; .exr/.hdr/.pfm: the raw counts)");
  sub->add_flag("--alpha", opt->format.alpha,
                "an alpha channel (.exr, .png): the share of a pixel's camera rays that hit something; the "
                "background is left out of the colour (premultiplied)");
  sub->add_option("--exposure", opt->format.exposure, "scale the colour by 2^EV before writing (stops)")
      ->check(CLI::Range(-100.0, 100.0));
  sub->add_option("--crop", opt->crop,
                  "render only pixels x0,y0 to x1,y1 (exclusive) of the image and write that region; its pixels "
                  "equal the whole render's (an .exr records where it lies: data window in the display window)")
      ->delimiter(',')
      ->expected(4);
  sub->add_flag("--half", opt->format.half, ".exr: colour as half floats (AOV layers stay 32-bit)");
  sub->add_option("--bits", opt->format.bits, ".png: 8 or 16 bits a channel")->check(CLI::IsMember({8, 16}))->capture_default_str();
  auto* maxError = sub->add_option("--max-error", opt->maxError,
                                   "render with the fastest measured setting whose error (--metric) is at most this "
                                   "(from the scene's trade table; measured first when there is none)")
                       ->check(nonNegativeNumber());
  sub->add_option("--budget-ms", opt->budgetMs, "render with the most accurate measured setting within this dispatch time")
      ->check(nonNegativeNumber())
      ->excludes(maxError);
  sub->add_option("--metric", opt->metric, "the error --max-error and --budget-ms go by")
      ->check(CLI::IsMember(errorMetricNames()))
      ->capture_default_str();
  opt->common.add(*sub);
  return [opt] { return runRender(*opt); };
}

}  // namespace vkm::cli
