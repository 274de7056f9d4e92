#include <memory>

#include "cli/device_option.h"
#include "cli/commands.h"
#include "core/threads.h"
#include "preview/preview_app.h"

namespace vkm::cli {

Command addPreviewCommand(CLI::App& app) {
  auto opt = std::make_shared<PreviewOptions>();
  auto cache = std::make_shared<CacheOptions>();
  CLI::App* sub = app.add_subcommand("preview", "open a window on a scene: interactive camera, progressive, hot reload");
  sub->add_option("scene", opt->scene, "scene JSON file (the built-in default scene without one)");
  sub->add_option("--width", opt->width, "window width")->check(CLI::Range(16u, 8192u));
  sub->add_option("--height", opt->height, "window height")->check(CLI::Range(16u, 8192u));
  addDeviceOption(*sub, opt->device, "auto, cpu or a device index");
  sub->add_option("--quality", opt->preset,
                  "a preset (draft, preview, final, reference: applied to the scene, as in render) or the starting "
                  "key: 1 draft, 2 sixteen samples, 3 the scene's (default), 4 four times the scene's")
      ->check(CLI::IsMember({"1", "2", "3", "4", "draft", "preview", "final", "reference"}));
  sub->add_option("--snapshot", opt->snapshot, "where P writes the accumulated image, numbered: FILE_0001.png, FILE_0002.png, ... (.png, .exr, ...)")
      ->capture_default_str();
  sub->add_flag("--show-help", opt->showHelp, "start with the key help and status drawn over the view (H toggles it)");
  sub->add_option("--frames", opt->frames, "render this many frames, then exit (scripted runs)");
  sub->add_option("--screenshot", opt->screenshot, "write the rendered view (the help overlay left out), then exit: after --frames N frames, or without --frames once the view has converged (PNG)");
  sub->add_option("--orbit", opt->orbitDegrees, "scripted: orbit this many degrees a frame ...");
  sub->add_option("--orbit-frames", opt->orbitFrames, "... during the first N frames");
  sub->add_option("--resize-at", opt->resizeAtFrame, "scripted: resize the window at this frame ...");
  sub->add_option("--resize-width", opt->resizeWidth, "... to this width");
  sub->add_option("--resize-height", opt->resizeHeight, "... and height");
  cache->add(*sub);
  auto sets = std::make_shared<std::vector<std::string>>();
  addSetOption(*sub, *sets);
  auto threads = std::make_shared<uint32_t>(0);
  addThreadsOption(*sub, *threads);
  return [opt, cache, sets, threads] {
    cache->apply();
    setThreadCount(*threads);
    PreviewOptions options = *opt;
    options.overrides = overridesFromCommandLine(*sets);
    if (options.preset.size() == 1) {  // a key, 1-4
      options.quality = options.preset[0] - '0';
      options.preset.clear();
    }
    return runPreview(options);
  };
}

}  // namespace vkm::cli
