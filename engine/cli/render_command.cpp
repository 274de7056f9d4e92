#include <cstdio>
#include <fstream>
#include <memory>

#include "cli/commands.h"
#include "cli/stats_json.h"
#include "core/error.h"
#include "core/timer.h"
#include "io/image_writer.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace vkm::cli {
namespace {

struct RenderOptions {
  std::string scene;
  std::string output = "vkmarch.png";
  std::string stats;
  CommonOptions common;
};

int runRender(const RenderOptions& opt) {
  Stopwatch total;
  // Everything that can be checked before any work is checked first: no file is left behind.
  checkOutputPath(opt.output);
  if (!opt.stats.empty() && opt.stats != "-") checkStatsPath(opt.stats);

  Stopwatch loadWatch;
  SceneDesc scene = opt.scene.empty() ? defaultScene() : loadScene(opt.scene);
  opt.common.applyTo(scene);
  double loadMs = loadWatch.ms();

  Context ctx(opt.common.contextOptions());
  RenderSettings settings = opt.common.renderSettings();
  Renderer renderer(ctx, scene, settings);
  FrameStats frame;
  RenderedImage image = renderer.render(&frame);

  Stopwatch encodeWatch;
  writeImage(opt.output, image);
  double encodeMs = encodeWatch.ms();
  if (frame.nonFiniteSamples)
    std::fprintf(stderr, "vkmarch: warning: %llu sample(s) were NaN or Inf and were written as 0\n",
                 static_cast<unsigned long long>(frame.nonFiniteSamples));
  std::printf("wrote %s (%ux%u, %u spp, %s) in %.0f ms on %s\n", opt.output.c_str(), image.width, image.height,
              renderer.samplesPerPixel(), settings.precision == Precision::Double ? "double" : "float", total.ms(),
              ctx.info().name.c_str());
  if (!opt.stats.empty()) {
    RenderReport report{scene.file, ctx.info(), renderer.setupStats(), frame, renderer.width(), renderer.height(),
                        renderer.samplesPerPixel(), loadMs, encodeMs, total.ms()};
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
  opt->common.add(*sub);
  return [opt] { return runRender(*opt); };
}

}  // namespace vkm::cli
