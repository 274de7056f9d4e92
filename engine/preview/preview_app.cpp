#include "preview/preview_app.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <OpenImageIO/imagebuf.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>
#include <cstdlib>
#include <memory>

#include "core/error.h"
#include "core/timer.h"
#include "io/atomic_file.h"
#include "io/image_writer.h"
#include "preview/camera_controller.h"
#include "preview/help_overlay.h"
#include "preview/swapchain.h"
#include "render/renderer.h"
#include "scene/quality_preset.h"
#include "scene/scene_loader.h"
#include "vulkan/check.h"
#include "vulkan/context.h"

namespace vkm {
namespace {

// The keys, as the overlay lists them (and the terminal, once at start).
const std::vector<std::string> kKeys = {
    "left drag: orbit      middle drag, shift+left drag: pan      wheel: dolly",
    "W A S D: fly      Q E: down, up",
    "R: reset camera      F: frame the scene",
    "1 2 3 4: quality (1, 16, the scene's, 4x its samples)",
    "P: save the image (numbered)      C: print the camera as JSON",
    "H: hide this help      Esc: quit",
};

void printKeys() {
  std::fprintf(stderr, "vkmarch preview keys: (H shows them over the view)\n");
  for (const std::string& k : kKeys) std::fprintf(stderr, "  %s\n", k.c_str());
}

// Linear float to 8-bit sRGB through a table (4096 steps over [0, 1]).
class SrgbEncoder {
 public:
  SrgbEncoder() {
    for (size_t i = 0; i < table_.size(); ++i) {
      double v = double(i) / double(table_.size() - 1);
      double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
      table_[i] = static_cast<uint8_t>(std::lround(std::clamp(s, 0.0, 1.0) * 255.0));
    }
  }
  uint8_t operator()(float v) const {
    float c = std::clamp(v, 0.0f, 1.0f);
    return table_[static_cast<size_t>(c * float(table_.size() - 1) + 0.5f)];
  }

 private:
  std::array<uint8_t, 4096> table_;
};

// Scales `image` (nearest) to w x h 8-bit pixels in the swapchain's byte order.
void encode(const RenderedImage& image, uint32_t w, uint32_t h, bool bgr, const SrgbEncoder& srgb,
            std::vector<uint8_t>& out) {
  out.resize(size_t(w) * h * 4);
  for (uint32_t y = 0; y < h; ++y) {
    uint32_t sy = std::min(image.height - 1, uint32_t(uint64_t(y) * image.height / h));
    for (uint32_t x = 0; x < w; ++x) {
      uint32_t sx = std::min(image.width - 1, uint32_t(uint64_t(x) * image.width / w));
      const float* p = &image.rgb[(size_t(sy) * image.width + sx) * 3];
      uint8_t* q = &out[(size_t(y) * w + x) * 4];
      q[bgr ? 2 : 0] = srgb(p[0]);
      q[1] = srgb(p[1]);
      q[bgr ? 0 : 2] = srgb(p[2]);
      q[3] = 255;
    }
  }
}

// Writes what the window shows (the presented bytes) as an 8-bit image, atomically.
void writeScreenshot(const std::string& path, const std::vector<uint8_t>& pixels, uint32_t w, uint32_t h, bool bgr) {
  std::vector<uint8_t> rgb(size_t(w) * h * 3);
  for (size_t i = 0; i < size_t(w) * h; ++i) {
    rgb[i * 3 + 0] = pixels[i * 4 + (bgr ? 2 : 0)];
    rgb[i * 3 + 1] = pixels[i * 4 + 1];
    rgb[i * 3 + 2] = pixels[i * 4 + (bgr ? 0 : 2)];
  }
  OIIO::ImageSpec spec(int(w), int(h), 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  OIIO::ImageBuf buf(spec, rgb.data());
  std::string temp = temporaryPathFor(path);
  if (!buf.write(temp)) {
    discardTemporary(temp);
    fail(ErrorKind::Input, path + ": cannot write screenshot: " + buf.geterror());
  }
  commitTemporary(temp, path);
}

double modificationTime(const std::string& path) {
  struct stat st{};
  if (stat(path.c_str(), &st) != 0) return 0;
  return double(st.st_mtim.tv_sec) + 1e-9 * double(st.st_mtim.tv_nsec);
}

// What the window's callbacks collect between frames: GLFW delivers every event at the next poll,
// so a key tapped while a 300 ms frame renders is still seen (polling key states would miss it).
struct Input {
  double wheel = 0;
  std::vector<int> presses;  // one-shot keys pressed since the last frame, in order
};

// The first free PATH_NNNN.EXT after the numbers already on disk: each P keeps its snapshot.
std::string numberedPath(const std::string& path, uint32_t& next) {
  std::filesystem::path p(path);
  for (;; ++next) {
    char number[16];
    std::snprintf(number, sizeof number, "_%04u", next);
    std::filesystem::path candidate = p.parent_path() / (p.stem().string() + number + p.extension().string());
    std::error_code ec;
    if (!std::filesystem::exists(candidate, ec)) return candidate.string();
  }
}

// The scene as the draft renders it while the camera moves: one bounce, small Warn grids.
SceneDesc draftScene(SceneDesc scene) {
  scene.quality.maxDepth = std::min(scene.quality.maxDepth, 1u);
  for (LightDesc& l : scene.lights)
    if (l.kind == LightKind::Warn) l.grid = glm::min(l.grid, glm::uvec2(2));
  return scene;
}

uint32_t targetSamples(int quality, const SceneDesc& scene) {
  switch (quality) {
    case 1: return 1;
    case 2: return 16;
    case 4: return std::min(4 * scene.samplesPerPixel, 1024u);
    default: return scene.samplesPerPixel;
  }
}

}  // namespace

int runPreview(const PreviewOptions& options) {
  // The scene with the quality preset (if any) applied, and the precision the preset asks for.
  Precision precision = Precision::Float;
  auto prepare = [&](SceneDesc s) {
    if (!options.preset.empty()) precision = applyQualityPreset(s, *parseQualityPreset(options.preset));
    return s;
  };
  SceneDesc scene = prepare(loadSceneOrDefault(options.scene, options.overrides));
  checkOutputPath(options.snapshot);
  if (!options.screenshot.empty()) checkOutputPath(options.screenshot);
  if (!glfwInit())
    fail(ErrorKind::Device, "vkmarch preview needs a display (set DISPLAY or WAYLAND_DISPLAY, or run under "
                            "xvfb-run); for headless work use vkmarch render or vkmarch batch");
  struct GlfwGuard {
    ~GlfwGuard() { glfwTerminate(); }
  } glfwGuard;
  if (!glfwVulkanSupported()) fail(ErrorKind::Device, "GLFW finds no Vulkan loader for windows on this display");

  // The window: the scene's size fitted into 960x540 unless given.
  uint32_t w = options.width, h = options.height;
  if (!w || !h) {
    double fit = std::min({1.0, 960.0 / scene.width, 540.0 / scene.height});
    w = std::max(1u, uint32_t(scene.width * fit));
    h = std::max(1u, uint32_t(scene.height * fit));
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  GLFWwindow* window = glfwCreateWindow(int(w), int(h), "vkmarch preview", nullptr, nullptr);
  if (!window) fail(ErrorKind::Device, "could not create a window on this display");
  struct WindowGuard {
    GLFWwindow* w;
    ~WindowGuard() { glfwDestroyWindow(w); }
  } windowGuard{window};
  Input input;
  glfwSetWindowUserPointer(window, &input);
  glfwSetScrollCallback(window, [](GLFWwindow* win, double, double dy) {
    static_cast<Input*>(glfwGetWindowUserPointer(win))->wheel += dy;
  });
  glfwSetKeyCallback(window, [](GLFWwindow* win, int key, int, int action, int) {
    if (action == GLFW_PRESS) static_cast<Input*>(glfwGetWindowUserPointer(win))->presses.push_back(key);
  });

  ContextOptions ctxOptions;
  ctxOptions.device = options.device;
  ctxOptions.validation = validationFromEnvironment();
  uint32_t extensionCount = 0;
  const char** extensions = glfwGetRequiredInstanceExtensions(&extensionCount);
  ctxOptions.instanceExtensions.assign(extensions, extensions + extensionCount);
  ctxOptions.deviceExtensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
  ctxOptions.queueFamilyFilter = [](VkInstance instance, VkPhysicalDevice device, uint32_t family) {
    return glfwGetPhysicalDevicePresentationSupport(instance, device, family) == GLFW_TRUE;
  };
  Context ctx(ctxOptions);
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VKM_CHECK(glfwCreateWindowSurface(ctx.instance(), window, nullptr, &surface));
  struct SurfaceGuard {
    VkInstance i;
    VkSurfaceKHR s;
    ~SurfaceGuard() { vkDestroySurfaceKHR(i, s, nullptr); }
  } surfaceGuard{ctx.instance(), surface};
  VkBool32 canPresent = VK_FALSE;
  VKM_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physicalDevice(), ctx.queueFamily(), surface, &canPresent));
  if (!canPresent) fail(ErrorKind::Device, ctx.info().name + " cannot present to this window");

  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(window, &fbw, &fbh);
  auto swapchain = std::make_unique<Swapchain>(ctx, surface, uint32_t(fbw), uint32_t(fbh));
  printKeys();
  // The help overlay needs a device that draws on the window's images; without one, H prints.
  std::unique_ptr<HelpOverlay> overlay;
  if (swapchain->drawable()) {
    try {
      overlay = std::make_unique<HelpOverlay>(ctx, window, *swapchain);
    } catch (const Error& e) {
      std::fprintf(stderr, "vkmarch preview: no help overlay: %s\n", e.what());
    }
  }

  SrgbEncoder srgb;
  CameraController controller;
  controller.reset(scene.camera, sceneBounds(scene));
  CameraDesc fileCamera = scene.camera;
  int quality = std::clamp(options.quality, 1, 4);
  std::unique_ptr<Renderer> full, draft;
  uint32_t accumulated = 0, target = targetSamples(quality, scene);
  bool needRebuild = true, showHelp = options.showHelp;
  // Frames presented since H was last pressed: a converged view is presented again for a toggle,
  // twice for a shown overlay (imgui sizes a new window on its first frame and draws it on the next).
  uint32_t overlayFrames = 0;
  auto overlayPending = [&] { return overlayFrames < (overlay && showHelp ? 2u : 1u); };
  std::string status;  // a reload error, shown in the title until the scene loads again
  double lastMtime = options.scene.empty() ? 0 : modificationTime(options.scene);
  Stopwatch clock, sinceMove, sinceCheck;
  double lastFrameTime = 0, fpsTime = 0;
  uint32_t fpsFrames = 0, presented = 0;
  double fps = 0, frameMs = 0;
  double lastX = 0, lastY = 0;
  glfwGetCursorPos(window, &lastX, &lastY);
  std::vector<uint8_t> pixels;
  uint32_t snapshotNumber = 1;
  const bool screenshotAtConvergence = !options.screenshot.empty() && !options.frames;
  RenderedImage shown;
  bool moved = false;  // the first frames refine at once: nothing has moved yet
  // For the closing report: draft frames and their time; when the last movement's refinement ended.
  uint32_t draftFrames = 0;
  double draftSeconds = 0, refineStart = -1, convergedAfter = -1;

  auto rebuild = [&] {
    RenderSettings fullSettings;
    fullSettings.width = uint32_t(fbw);
    fullSettings.height = uint32_t(fbh);
    fullSettings.samplesPerPixel = target;
    fullSettings.precision = precision;
    full = std::make_unique<Renderer>(ctx, scene, fullSettings);
    // The draft: a quarter of the pixels, one sample, one bounce, small Warn grids.
    SceneDesc quick = draftScene(scene);
    RenderSettings draftSettings = fullSettings;
    draftSettings.width = std::max(1, fbw / 2);
    draftSettings.height = std::max(1, fbh / 2);
    draftSettings.samplesPerPixel = 1;
    draft = std::make_unique<Renderer>(ctx, quick, draftSettings);
    accumulated = 0;
    needRebuild = false;
  };

  while (!glfwWindowShouldClose(window)) {
    glfwPollEvents();
    double now = clock.ms() * 1e-3, dt = std::min(now - lastFrameTime, 0.25);
    lastFrameTime = now;
    bool changed = false;

    // Scripted moves and resizes (automation and tests).
    if (presented < options.orbitFrames && options.orbitDegrees != 0) {
      controller.orbit(-options.orbitDegrees / 0.005 * (3.14159265358979 / 180.0), 0);
      changed = true;
    }
    if (options.resizeAtFrame && presented == options.resizeAtFrame && options.resizeWidth && options.resizeHeight)
      glfwSetWindowSize(window, int(options.resizeWidth), int(options.resizeHeight));

    // Mouse: orbit, pan; wheel: dolly.
    double x = 0, y = 0;
    glfwGetCursorPos(window, &x, &y);
    double dx = x - lastX, dy = y - lastY;
    lastX = x;
    lastY = y;
    bool shift = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(window, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    bool left = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    bool middle = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    if ((dx != 0 || dy != 0) && (left || middle)) {
      if (middle || shift) controller.pan(dx, dy, fbh);
      else controller.orbit(dx, dy);
      changed = true;
    }
    if (input.wheel != 0) {
      controller.dolly(input.wheel);
      input.wheel = 0;
      changed = true;
    }
    glm::dvec3 flyDir(0);
    auto held = [&](int key) { return glfwGetKey(window, key) == GLFW_PRESS; };
    if (held(GLFW_KEY_W)) flyDir.z += 1;
    if (held(GLFW_KEY_S)) flyDir.z -= 1;
    if (held(GLFW_KEY_D)) flyDir.x += 1;
    if (held(GLFW_KEY_A)) flyDir.x -= 1;
    if (held(GLFW_KEY_E)) flyDir.y += 1;
    if (held(GLFW_KEY_Q)) flyDir.y -= 1;
    if (flyDir != glm::dvec3(0)) {
      controller.fly(flyDir, dt);
      changed = true;
    }
    // One-shot keys: every press since the last frame, from the key callback.
    std::vector<int> presses;
    presses.swap(input.presses);
    for (int key : presses) {
    auto pressed = [&](int k) { return key == k; };
    if (pressed(GLFW_KEY_ESCAPE)) glfwSetWindowShouldClose(window, GLFW_TRUE);
    if (pressed(GLFW_KEY_R)) {
      controller.reset(fileCamera, sceneBounds(scene));
      changed = true;
    }
    if (pressed(GLFW_KEY_F)) {
      controller.frame(sceneBounds(scene), double(w) / double(h));
      changed = true;
    }
    if (pressed(GLFW_KEY_H)) {
      showHelp = !showHelp;
      overlayFrames = 0;
      if (!overlay) printKeys();
    }
    if (pressed(GLFW_KEY_C)) {
      const CameraDesc& c = controller.camera();
      std::printf("\"camera\": { \"position\": [%.6g, %.6g, %.6g], \"look_at\": [%.6g, %.6g, %.6g], "
                  "\"up\": [%.6g, %.6g, %.6g], \"fov\": %.6g }\n",
                  c.position.x, c.position.y, c.position.z, c.lookAt.x, c.lookAt.y, c.lookAt.z, c.up.x, c.up.y, c.up.z,
                  c.fovY);
      std::fflush(stdout);
    }
    for (int q = 1; q <= 4; ++q)
      if (pressed(GLFW_KEY_0 + q) && q != quality) {
        quality = q;
        target = targetSamples(quality, scene);
        needRebuild = true;
      }
    if (pressed(GLFW_KEY_P) && !shown.rgb.empty()) {
      try {
        std::string path = numberedPath(options.snapshot, snapshotNumber);
        writeImage(path, shown);
        std::fprintf(stderr, "vkmarch preview: wrote %s (%u samples)\n", path.c_str(), accumulated);
      } catch (const Error& e) {
        std::fprintf(stderr, "vkmarch preview: %s\n", e.what());
      }
    }
    }

    // Hot reload: the file is checked four times a second; a broken file keeps the last good scene.
    if (!options.scene.empty() && sinceCheck.ms() > 250) {
      sinceCheck.restart();
      double mtime = modificationTime(options.scene);
      if (mtime != lastMtime) {
        lastMtime = mtime;
        try {
          SceneDesc next = prepare(loadScene(options.scene, options.overrides));
          bool cameraEdited = next.camera.position != fileCamera.position || next.camera.lookAt != fileCamera.lookAt ||
                              next.camera.fovY != fileCamera.fovY || next.camera.up != fileCamera.up;
          CameraDesc keep = controller.camera();
          scene = next;
          fileCamera = next.camera;
          controller.reset(cameraEdited ? next.camera : keep, sceneBounds(scene));
          target = targetSamples(quality, scene);
          needRebuild = true;
          status.clear();
          std::fprintf(stderr, "vkmarch preview: reloaded %s\n", options.scene.c_str());
        } catch (const Error& e) {
          status = e.what();
          std::fprintf(stderr, "vkmarch preview: reload failed, keeping the last good scene: %s\n", e.what());
        }
      }
    }

    // Window size: minimised windows wait; a new size rebuilds the swapchain and renderers.
    int nw = 0, nh = 0;
    glfwGetFramebufferSize(window, &nw, &nh);
    if (nw == 0 || nh == 0) {
      glfwWaitEventsTimeout(0.1);
      continue;
    }
    if (nw != fbw || nh != fbh) {
      fbw = nw;
      fbh = nh;
      swapchain->recreate(uint32_t(fbw), uint32_t(fbh));
      std::fprintf(stderr, "vkmarch preview: swapchain recreated at %dx%d\n", fbw, fbh);
      needRebuild = true;
    }
    if (needRebuild) rebuild();
    if (changed) {
      moved = true;
      sinceMove.restart();
    }

    Stopwatch frameWatch;
    SceneDesc view = scene;
    view.camera = controller.camera();
    bool drafting = moved && sinceMove.ms() < 150;
    if (drafting || (moved && accumulated == 0)) {
      if (!draft->update(draftScene(view)) || !full->update(view)) rebuild();
      shown = draft->render();
      accumulated = 0;
      moved = drafting;
      ++draftFrames;
      draftSeconds += frameWatch.ms() * 1e-3;
      refineStart = -1;
      convergedAfter = -1;
    } else if (accumulated < target) {
      if (accumulated == 0 && !full->update(view)) rebuild();
      if (refineStart < 0) refineStart = now;
      shown = full->renderSamples(accumulated, accumulated + 1);
      ++accumulated;
      if (accumulated == target) convergedAfter = clock.ms() * 1e-3 - refineStart;
    } else if (!options.frames && !(screenshotAtConvergence && presented > 0) && !overlayPending()) {
      glfwWaitEventsTimeout(0.05);  // converged: nothing to do until something changes
      continue;
    }
    encode(shown, uint32_t(fbw), uint32_t(fbh), swapchain->bgr(), srgb, pixels);
    Swapchain::Overlay drawOverlay;
    if (overlay && showHelp) {
      char line[3][512];
      std::snprintf(line[0], sizeof line[0], "%s | %s", scene.file.empty() ? "built-in scene" : scene.file.c_str(),
                    ctx.info().name.c_str());
      std::snprintf(line[1], sizeof line[1], "last frame %.0f ms (%.1f fps) | %u/%u samples | %s | quality %d",
                    frameMs, frameMs > 0 ? 1e3 / frameMs : 0.0, accumulated, target,
                    drafting ? "draft (moving)" : accumulated >= target ? "converged" : "refining", quality);
      std::snprintf(line[2], sizeof line[2], "%s", status.empty() ? "" : ("reload failed: " + status).c_str());
      std::vector<std::string> state = {line[0], line[1]};
      if (!status.empty()) state.push_back(line[2]);
      overlay->build(kKeys, state);
      drawOverlay = [&](VkCommandBuffer cmd, uint32_t index) { overlay->record(cmd, index); };
    }
    ++overlayFrames;
    if (!swapchain->present(pixels, uint32_t(fbw), uint32_t(fbh), drawOverlay))
      std::fprintf(stderr, "vkmarch preview: swapchain recreated\n");
    ++presented;
    frameMs = frameWatch.ms();

    ++fpsFrames;
    if (now - fpsTime >= 1.0) {
      fps = fpsFrames / (now - fpsTime);
      fpsFrames = 0;
      fpsTime = now;
    }
    char title[512];
    std::snprintf(title, sizeof title, "vkmarch preview | %s | %.1f fps, %.0f ms | %u/%u samples | %s q%d | %s%s%s",
                  scene.file.c_str(), fps, frameMs, accumulated, target, drafting ? "draft" : "refining", quality,
                  ctx.info().name.c_str(), showHelp ? "" : " | H: help",
                  status.empty() ? "" : (" | ERROR: " + status).c_str());
    glfwSetWindowTitle(window, title);

    // --screenshot without --frames: the first converged frame, then exit.
    bool converged = screenshotAtConvergence && accumulated >= target && !drafting;
    if ((options.frames && presented >= options.frames) || converged) {
      if (!options.screenshot.empty()) {
        writeScreenshot(options.screenshot, pixels, uint32_t(fbw), uint32_t(fbh), swapchain->bgr());
        std::fprintf(stderr, "vkmarch preview: %u frames, %u samples accumulated, wrote %s (%dx%d)\n", presented,
                     accumulated, options.screenshot.c_str(), fbw, fbh);
      }
      if (draftFrames)
        std::fprintf(stderr, "vkmarch preview: %u draft frames while moving at %.1f fps (%.0f ms each)\n", draftFrames,
                     draftFrames / std::max(draftSeconds, 1e-9), 1e3 * draftSeconds / draftFrames);
      if (convergedAfter >= 0)
        std::fprintf(stderr, "vkmarch preview: converged to %u samples %.2f s after the camera stopped\n", target,
                     convergedAfter);
      {
      }
      break;
    }
  }
  vkDeviceWaitIdle(ctx.device());
  return validationFromEnvironment() == Validation::Fatal && ctx.validationMessages() ? 5 : 0;
}

}  // namespace vkm
