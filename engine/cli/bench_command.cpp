// `vkmarch bench`: renders each scene repeatedly on one device and reports medians.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "cli/commands.h"
#include "cli/stats_json.h"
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

int runBench(const BenchOptions& opt) {
  if (!opt.json.empty() && opt.json != "-") checkStatsPath(opt.json);
  std::vector<std::string> scenes = opt.scenes;
  if (scenes.empty()) scenes.push_back("");  // the built-in default scene
  // Load every scene before touching the device: a bad scene fails fast.
  std::vector<SceneDesc> descs;
  for (const std::string& s : scenes) {
    descs.push_back(s.empty() ? defaultScene() : loadScene(s));
    opt.common.applyTo(descs.back());
  }

  Context ctx(opt.common.contextOptions());
  const DeviceInfo& dev = ctx.info();
  std::printf("device: %s (%s), driver %s: %s\n", dev.name.c_str(), dev.typeName().c_str(), dev.driverName.c_str(),
              dev.driverInfo.c_str());
  nlohmann::json results = nlohmann::json::array();
  for (const SceneDesc& scene : descs) {
    RenderSettings settings = opt.common.renderSettings();
    settings.progress = false;
    Stopwatch setupWatch;
    Renderer renderer(ctx, scene, settings);
    FrameStats frame;
    Stopwatch firstWatch;
    renderer.render(&frame);  // the first dispatch of a pipeline pays llvmpipe's lazy JIT
    double firstFrameMs = firstWatch.ms();
    for (uint32_t i = 1; i < opt.warmup; ++i) renderer.render(&frame);
    std::vector<double> dispatch, whole, mrays;
    for (uint32_t i = 0; i < opt.frames; ++i) {
      renderer.render(&frame);
      dispatch.push_back(frame.dispatchGpuMs);
      whole.push_back(frame.frameMs);
      mrays.push_back(double(frame.rays()) / (frame.dispatchGpuMs * 1e-3) * 1e-6);
    }
    Summary d = summarize(dispatch), w = summarize(whole), r = summarize(mrays);
    const SetupStats& setup = renderer.setupStats();
    std::printf("\nscene: %s\n", scene.file.c_str());
    std::printf("  resolution     %ux%u, %u spp, %s\n", renderer.width(), renderer.height(), renderer.samplesPerPixel(),
                setup.features.c_str());
    std::printf("  dispatch ms    median %8.2f   min %8.2f   max %8.2f   (GPU timestamps, %u frames)\n", d.median,
                d.min, d.max, opt.frames);
    std::printf("  frame ms       median %8.2f   min %8.2f   max %8.2f   (incl. readback)\n", w.median, w.min, w.max);
    std::printf("  Mrays/s        median %8.1f   (%llu primary + %llu secondary: shadow, reflected, refracted; counted)\n", r.median,
                static_cast<unsigned long long>(frame.primaryRays), static_cast<unsigned long long>(frame.secondaryRays));
    std::printf("  compile ms %.1f, pipeline ms %.1f, upload ms %.1f, first frame ms %.1f\n", setup.compileMs,
                setup.pipelineMs, setup.uploadMs, firstFrameMs);
    if (setup.meshInstances)
      std::printf("  meshes         %llu triangles in %llu instances (%s): BVH build %.1f ms%s, %.1f MiB on the device\n",
                  static_cast<unsigned long long>(setup.meshTriangles), static_cast<unsigned long long>(setup.meshInstances),
                  (setup.meshBackend + (setup.meshFetch.empty() ? "" : ", " + setup.meshFetch) +
                   (setup.meshPackets ? ", packets" : "")).c_str(),
                  setup.bvhBuildMs,
                  setup.accelBuildMs > 0 ? (", driver structures " + std::to_string(int(setup.accelBuildMs + 0.5)) + " ms").c_str() : "",
                  double(setup.meshGpuBytes) / double(1 << 20));
    nlohmann::json sdfJson;
    if (!scene.sdfObjects.empty()) sdfJson = benchSdf(ctx, scene, settings, d.median, opt);
    results.push_back({{"sdf", sdfJson},
                       {"scene", scene.file},
                       {"width", renderer.width()},
                       {"height", renderer.height()},
                       {"samples_per_pixel", renderer.samplesPerPixel()},
                       {"features", setup.features},
                       {"frames", opt.frames},
                       {"dispatch_ms", summaryJson(d)},
                       {"frame_ms", summaryJson(w)},
                       {"mrays_per_s", summaryJson(r)},
                       {"primary_rays", frame.primaryRays},
                       {"secondary_rays", frame.secondaryRays},
                       {"compile_ms", setup.compileMs},
                       {"pipeline_ms", setup.pipelineMs},
                       {"upload_ms", setup.uploadMs},
                       {"first_frame_ms", firstFrameMs},
                       {"mesh", setup.meshInstances ? meshStatsJson(setup) : nlohmann::json()}});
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
  sub->add_flag("--sdf-compare", opt->sdfCompare,
                "SDF scenes: also time plain sphere tracing (omega 1) and marching without bounds, interleaved");
  opt->common.add(*sub);
  return [opt] { return runBench(*opt); };
}

}  // namespace vkm::cli
