// `vkmarch bench`: renders each scene repeatedly on one device and reports medians.
#include <stdlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "cli/commands.h"
#include "cli/stats_json.h"
#include "core/error.h"
#include "core/timer.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace vkm::cli {
namespace {

struct BenchOptions {
  std::vector<std::string> scenes;
  uint32_t frames = 10;
  uint32_t warmup = 2;
  std::string json;
  bool sdfCompare = false;  // also time SDF scenes with plain sphere tracing and without bounds
  bool knobCompare = false;  // also time the scene with its knobs as specialization constants
  std::vector<std::string> shadersFrom;  // also time the scene compiled from these compute/ folders
  bool shaderCompare = false;            // also time the über shader against the specialized one
  bool cold = false;         // empty caches: a temporary vkmarch and Mesa cache folder
  CommonOptions common;
};

struct Summary {
  double median, min, max;
};

Summary summarize(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {median, v.front(), v.back()};
}

nlohmann::json summaryJson(const Summary& s) { return {{"median", s.median}, {"min", s.min}, {"max", s.max}}; }

// Median dispatch ms of `frames` renders of each renderer, interleaved frame by frame so both see
// the same machine load.
std::vector<double> interleavedMedians(std::vector<Renderer*> renderers, uint32_t frames) {
  std::vector<std::vector<double>> ms(renderers.size());
  for (uint32_t i = 0; i < frames; ++i)
    for (size_t r = 0; r < renderers.size(); ++r) {
      FrameStats f;
      renderers[r]->render(&f);
      ms[r].push_back(f.dispatchGpuMs);
    }
  std::vector<double> medians;
  for (auto& v : ms) medians.push_back(summarize(v).median);
  return medians;
}

// SDF scenes: the steps a frame takes (one counted frame: a shader variant of its own), steps per
// second at the timed median, and with --sdf-compare what over-relaxation and bounds save.
nlohmann::json benchSdf(const Context& ctx, const SceneDesc& scene, RenderSettings settings, double medianMs,
                        const BenchOptions& opt) {
  settings.sdfStats = true;
  FrameStats counted;
  Renderer(ctx, scene, settings).render(&counted);
  const SdfStats& s = counted.sdf;
  double stepsPerS = double(s.steps) / (medianMs * 1e-3);
  std::printf("  SDF steps      %.2f M a frame, %.1f per march (max %u), %llu of %llu marches at the step limit; "
              "%.1f M steps/s\n",
              double(s.steps) * 1e-6, s.meanSteps(), s.maxSteps, static_cast<unsigned long long>(s.stepLimitHits),
              static_cast<unsigned long long>(s.marches), stepsPerS * 1e-6);
  nlohmann::json j = sdfStatsJson(s, medianMs);
  if (!opt.sdfCompare) return j;

  settings.sdfStats = false;
  SceneDesc plain = scene, unbounded = scene;
  plain.quality.sdfRelaxation = 1;
  unbounded.quality.sdfBounds = false;
  Renderer relaxedR(ctx, scene, settings), plainR(ctx, plain, settings), unboundedR(ctx, unbounded, settings);
  for (Renderer* r : {&relaxedR, &plainR, &unboundedR}) r->render();  // JIT
  std::vector<double> m = interleavedMedians({&relaxedR, &plainR, &unboundedR}, opt.frames);
  settings.sdfStats = true;
  FrameStats plainCounted;
  Renderer(ctx, plain, settings).render(&plainCounted);
  std::printf("  SDF compare    dispatch ms median: omega %.2f %.2f, plain (omega 1) %.2f, no bounds %.2f "
              "(interleaved, %u frames each)\n",
              scene.quality.sdfRelaxation, m[0], m[1], m[2], opt.frames);
  std::printf("                 over-relaxation: %.2fx faster, %.1f%% fewer steps (%.1f vs %.1f per march); "
              "bounds: %.2fx faster\n",
              m[1] / m[0], 100.0 * (1.0 - double(s.steps) / double(std::max<uint64_t>(plainCounted.sdf.steps, 1))),
              s.meanSteps(), plainCounted.sdf.meanSteps(), m[2] / m[0]);
  j["compare"] = {{"relaxation", scene.quality.sdfRelaxation}, {"relaxed_ms", m[0]},          {"plain_ms", m[1]},
                  {"unbounded_ms", m[2]},                      {"plain_steps", plainCounted.sdf.steps},
                  {"relaxation_speedup", m[1] / m[0]},         {"bounds_speedup", m[2] / m[0]}};
  return j;
}

// One way of building the scene's renderer, timed against others.
struct Variant {
  std::string name;
  RenderSettings settings;
  std::string shaderDir;  // VKMARCH_SHADER_DIR while its shader compiles (empty: the built-in shaders)
};

// Builds each variant (set-up and JIT measured per variant), then times them interleaved frame by
// frame, so all see the same machine load. Prints one line, "  LABEL  name ms, name ms (ratios)".
nlohmann::json benchVariants(const Context& ctx, const SceneDesc& scene, const std::vector<Variant>& variants,
                             const char* label, uint32_t frames) {
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (const Variant& v : variants) {
    if (!v.shaderDir.empty()) setenv("VKMARCH_SHADER_DIR", v.shaderDir.c_str(), 1);
    renderers.push_back(std::make_unique<Renderer>(ctx, scene, v.settings));
    if (!v.shaderDir.empty()) unsetenv("VKMARCH_SHADER_DIR");
  }
  std::vector<Renderer*> raw;
  for (auto& r : renderers) raw.push_back(r.get());
  std::vector<double> m = interleavedMedians(raw, frames);
  std::printf("  %-14s dispatch ms median:", label);
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < variants.size(); ++i) {
    const SetupStats& s = renderers[i]->setupStats();
    std::printf("%s %s %.2f", i ? "," : "", variants[i].name.c_str(), m[i]);
    if (i) std::printf(" (%.3fx)", m[i] / m[0]);
    j[variants[i].name] = {{"dispatch_ms", m[i]},   {"ratio_to_first", m[i] / m[0]}, {"compile_ms", s.compileMs},
                           {"pipeline_ms", s.pipelineMs}, {"jit_ms", s.jitMs},       {"features", s.features}};
  }
  std::printf("; interleaved, %u frames each\n", frames);
  std::printf("  %-14s set-up (compile + pipeline + JIT) ms:", "");
  for (size_t i = 0; i < variants.size(); ++i) {
    const SetupStats& s = renderers[i]->setupStats();
    std::printf("%s %s %.0f", i ? "," : "", variants[i].name.c_str(), s.compileMs + s.pipelineMs + s.jitMs);
  }
  std::printf("\n");
  return j;
}

// A fresh temporary folder for --cold, removed at exit.
struct TemporaryFolder {
  std::filesystem::path path;
  TemporaryFolder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "vkmarch-cold-XXXXXX").string();
    if (!mkdtemp(pattern.data())) fail(ErrorKind::Input, "--cold: cannot create a temporary cache folder");
    path = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// One scene's figures: set-up, the first frame, then the warm frames' medians.
struct SceneBench {
  SetupStats setup;
  double setupMs = 0, firstFrameMs = 0;
  Summary dispatch, frame, mrays;
  FrameStats last;
  uint32_t width = 0, height = 0, spp = 0;
};

SceneBench measureScene(const Context& ctx, const SceneDesc& scene, const RenderSettings& settings,
                        const BenchOptions& opt) {
  SceneBench b;
  Stopwatch setupWatch;
  Renderer renderer(ctx, scene, settings);  // compiles, creates the pipeline, uploads, pays the JIT
  b.setupMs = setupWatch.ms();
  Stopwatch firstWatch;
  renderer.recycle(renderer.render(&b.last));  // each frame converts into the last one's memory
  b.firstFrameMs = firstWatch.ms();
  for (uint32_t i = 1; i < opt.warmup; ++i) renderer.recycle(renderer.render(&b.last));
  std::vector<double> dispatch, whole, mrays;
  for (uint32_t i = 0; i < opt.frames; ++i) {
    renderer.recycle(renderer.render(&b.last));
    dispatch.push_back(b.last.dispatchGpuMs);
    whole.push_back(b.last.frameMs);
    mrays.push_back(double(b.last.rays()) / (b.last.dispatchGpuMs * 1e-3) * 1e-6);
  }
  b.dispatch = summarize(dispatch);
  b.frame = summarize(whole);
  b.mrays = summarize(mrays);
  b.setup = renderer.setupStats();
  b.width = renderer.width();
  b.height = renderer.height();
  b.spp = renderer.samplesPerPixel();
  return b;
}

void printScene(const SceneDesc& scene, const SceneBench& b, const BenchOptions& opt) {
  const SetupStats& setup = b.setup;
  std::printf("\nscene: %s\n", scene.file.c_str());
  std::printf("  resolution     %ux%u, %u spp, %s\n", b.width, b.height, b.spp, setup.features.c_str());
  std::printf("  dispatch ms    median %8.2f   min %8.2f   max %8.2f   (GPU timestamps, %u frames)\n", b.dispatch.median,
              b.dispatch.min, b.dispatch.max, opt.frames);
  std::printf("  frame ms       median %8.2f   min %8.2f   max %8.2f   (incl. readback)\n", b.frame.median, b.frame.min,
              b.frame.max);
  std::printf("  Mrays/s        median %8.1f   (%llu primary + %llu secondary: shadow, reflected, refracted; counted)\n",
              b.mrays.median, static_cast<unsigned long long>(b.last.primaryRays),
              static_cast<unsigned long long>(b.last.secondaryRays));
  std::printf("  set-up ms      %.1f%s: compile %.1f (SPIR-V %s), pipeline %.1f, JIT %.1f, upload %.1f; "
              "first frame %.1f, so %.1f ms to the first image\n",
              b.setupMs, opt.cold ? " (cold caches)" : "", setup.compileMs, setup.spirvSource.c_str(), setup.pipelineMs,
              setup.jitMs, setup.uploadMs, b.firstFrameMs, b.setupMs + b.firstFrameMs);
  if (setup.meshInstances)
    std::printf("  meshes         %llu triangles in %llu instances (%s): BVH %s %.1f ms%s, written in %.1f ms, "
                "%.1f MiB on the device\n",
                static_cast<unsigned long long>(setup.meshTriangles), static_cast<unsigned long long>(setup.meshInstances),
                (setup.meshBackend + (setup.meshBvhWidth == 4 ? "4" : "") +
                 (setup.meshFetch.empty() ? "" : ", " + setup.meshFetch) +
                 (setup.meshPackets ? ", packets" : "")).c_str(),
                setup.bvhsCached ? "from the cache in" : "build", setup.bvhBuildMs,
                setup.accelBuildMs > 0 ? (", driver structures " + std::to_string(int(setup.accelBuildMs + 0.5)) + " ms").c_str() : "",
                setup.meshWriteMs, double(setup.meshGpuBytes) / double(1 << 20));
}

nlohmann::json sceneJson(const SceneDesc& scene, const SceneBench& b, const BenchOptions& opt) {
  const SetupStats& setup = b.setup;
  return {{"scene", scene.file},
          {"width", b.width},
          {"height", b.height},
          {"samples_per_pixel", b.spp},
          {"features", setup.features},
          {"frames", opt.frames},
          {"dispatch_ms", summaryJson(b.dispatch)},
          {"frame_ms", summaryJson(b.frame)},
          {"mrays_per_s", summaryJson(b.mrays)},
          {"primary_rays", b.last.primaryRays},
          {"secondary_rays", b.last.secondaryRays},
          {"compile_ms", setup.compileMs},
          {"spirv", setup.spirvSource},
          {"pipeline_ms", setup.pipelineMs},
          {"jit_ms", setup.jitMs},
          {"upload_ms", setup.uploadMs},
          {"setup_ms", b.setupMs},
          {"first_frame_ms", b.firstFrameMs},
          {"first_image_ms", b.setupMs + b.firstFrameMs},
          {"cold", opt.cold},
          {"mesh", setup.meshInstances ? meshStatsJson(setup) : nlohmann::json()}};
}

// --knob-compare, --shader-compare and --shaders-from: the scene's variants timed side by side.
void compareVariants(const Context& ctx, const SceneDesc& scene, const RenderSettings& settings,
                     const BenchOptions& opt, nlohmann::json& out) {
  out["knobs"] = nullptr;
  out["shader_variants"] = nlohmann::json::object();
  if (opt.knobCompare) {
    RenderSettings constant = settings;
    constant.constantKnobs = true;
    out["knobs"] = benchVariants(ctx, scene, {{"run-time", settings, ""}, {"constants", constant, ""}}, "knobs", opt.frames);
  }
  if (opt.shaderCompare) {
    RenderSettings a = settings, b = settings;
    a.uberShader = false;
    b.uberShader = true;
    out["shader_variants"]["uber"] =
        benchVariants(ctx, scene, {{"specialized", a, ""}, {"uber", b, ""}}, "shader", opt.frames);
  }
  if (!opt.shadersFrom.empty()) {
    std::vector<Variant> variants{{"built-in", settings, ""}};
    for (const std::string& dir : opt.shadersFrom) variants.push_back({dir, settings, dir});
    out["shader_variants"]["from"] = benchVariants(ctx, scene, variants, "shaders", opt.frames);
  }
}

int runBench(const BenchOptions& opt) {
  if (!opt.json.empty() && opt.json != "-") checkStatsPath(opt.json);
  std::optional<TemporaryFolder> coldFolder;
  CommonOptions common = opt.common;
  if (opt.cold) {
    // Empty caches: ours and Mesa's (overriding MESA_SHADER_CACHE_DIR), so cold figures repeat.
    coldFolder.emplace();
    common.cache = {coldFolder->path.string(), false};
    setenv("MESA_SHADER_CACHE_DIR", (coldFolder->path / "mesa").c_str(), 1);
  }
  std::vector<std::string> scenes = opt.scenes;
  if (scenes.empty()) scenes.push_back("");  // the built-in default scene
  // Load every scene before touching the device: a bad scene fails fast.
  std::vector<SceneDesc> descs;
  SceneOverrides overrides = opt.common.sceneOverrides();
  for (const std::string& s : scenes) {
    descs.push_back(loadSceneOrDefault(s, overrides));
    opt.common.applyTo(descs.back());
  }

  Context ctx(common.contextOptions());
  const DeviceInfo& dev = ctx.info();
  std::printf("device: %s (%s), driver %s: %s\n", dev.name.c_str(), dev.typeName().c_str(), dev.driverName.c_str(),
              dev.driverInfo.c_str());
  nlohmann::json results = nlohmann::json::array();
  for (const SceneDesc& scene : descs) {
    RenderSettings settings = opt.common.renderSettings();
    SceneBench b = measureScene(ctx, scene, settings, opt);
    printScene(scene, b, opt);
    nlohmann::json j = sceneJson(scene, b, opt);
    j["sdf"] = scene.sdfObjects.empty() ? nlohmann::json() : benchSdf(ctx, scene, settings, b.dispatch.median, opt);
    compareVariants(ctx, scene, settings, opt, j);
    results.push_back(std::move(j));
  }
  if (!opt.json.empty()) writeStatsJson(opt.json, {{"device", deviceJson(dev)}, {"scenes", results}});
  return validationExitCode(ctx);
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand("bench", "render scenes repeatedly and report per-frame timings");
  sub->add_option("scenes", opt->scenes, "scene files (default: the built-in default scene)");
  sub->add_option("--frames", opt->frames, "timed frames per scene")->check(CLI::Range(1u, 100000u))->capture_default_str();
  sub->add_option("--warmup", opt->warmup, "untimed frames first (the first pays the JIT)")
      ->check(CLI::Range(1u, 1000u))
      ->capture_default_str();
  sub->add_option("--json", opt->json, "also write the results as JSON (- for stdout)");
  sub->add_flag("--knob-compare", opt->knobCompare,
                "also time each scene with spp, max depth and SDF steps as specialization constants, interleaved");
  sub->add_flag("--shader-compare", opt->shaderCompare,
                "also time each scene with the über shader against the specialized one, interleaved");
  sub->add_option("--shaders-from", opt->shadersFrom,
                  "also time each scene compiled from this compute/ folder (A/B of shader changes), interleaved");
  sub->add_flag("--cold", opt->cold,
                "start with empty caches (temporary vkmarch and Mesa shader cache folders): reproducible cold set-up");
  sub->add_flag("--sdf-compare", opt->sdfCompare,
                "SDF scenes: also time plain sphere tracing (omega 1) and marching without bounds, interleaved");
  opt->common.add(*sub);
  return [opt] { return runBench(*opt); };
}

}  // namespace vkm::cli
