#include "preview/preview_app.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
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
#include "preview/preview_window.h"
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
  // The bytes as [0, 1] values, stored as they are: 8 bits give each byte back exactly.
  std::vector<float> rgb(size_t(w) * h * 3);
  for (size_t i = 0; i < size_t(w) * h; ++i) {
    rgb[i * 3 + 0] = float(pixels[i * 4 + (bgr ? 2 : 0)]) / 255.0f;
    rgb[i * 3 + 1] = float(pixels[i * 4 + 1]) / 255.0f;
    rgb[i * 3 + 2] = float(pixels[i * 4 + (bgr ? 0 : 2)]) / 255.0f;
  }
  ImageMetadata metadata;
  metadata.text.emplace_back("oiio:ColorSpace", "sRGB");
  writeDataImage(path, w, h, 3, rgb, metadata);
}

double modificationTime(const std::string& path) {
  struct stat st{};
  if (stat(path.c_str(), &st) != 0) return 0;
  return double(st.st_mtim.tv_sec) + 1e-9 * double(st.st_mtim.tv_nsec);
}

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
// One preview: the window's state between frames and what each frame does.
class PreviewSession {
 public:
  PreviewSession(const PreviewOptions& options, SceneDesc scene, PreviewWindow& window)
      : options_(options), window_(window), ctx_(window.context()) {
    scene_ = prepare(std::move(scene));
    window.framebufferSize(fbw_, fbh_);
    swapchain_ = std::make_unique<Swapchain>(ctx_, window.surface(), uint32_t(fbw_), uint32_t(fbh_));
    printKeys();
    // The help overlay needs a device that draws on the window's images; without one, H prints.
    if (swapchain_->drawable()) {
      try {
        overlay_ = std::make_unique<HelpOverlay>(ctx_, window.handle(), *swapchain_);
      } catch (const Error& e) {
        std::fprintf(stderr, "vkmarch preview: no help overlay: %s\n", e.what());
      }
    }
    controller_.reset(scene_.camera, sceneBounds(scene_));
    fileCamera_ = scene_.camera;
    quality_ = std::clamp(options.quality, 1, 4);
    target_ = targetSamples(quality_, scene_);
    showHelp_ = options.showHelp;
    lastMtime_ = options.scene.empty() ? 0 : modificationTime(options.scene);
    glfwGetCursorPos(window.handle(), &lastX_, &lastY_);
  }

  // Runs until the window closes or the scripted frames are done; returns the exit status.
  int run() {
    GLFWwindow* window = window_.handle();
    while (!glfwWindowShouldClose(window)) {
      glfwPollEvents();
      double now = clock_.ms() * 1e-3, dt = std::min(now - lastFrameTime_, 0.25);
      lastFrameTime_ = now;
      bool changed = scriptedMoves();
      changed = pointerAndFlight(dt) || changed;
      std::vector<int> presses;
      presses.swap(window_.input().presses);
      for (int key : presses) changed = keyPressed(key) || changed;
      reloadIfChanged();
      if (!fitWindow()) continue;
      if (needRebuild_) rebuild();
      if (changed) {
        moved_ = true;
        sinceMove_.restart();
      }
      Stopwatch frameWatch;
      if (!renderStep()) {
        glfwWaitEventsTimeout(0.05);  // converged: nothing to do until something changes
        continue;
      }
      present();
      frameMs_ = frameWatch.ms();
      updateTitle(now);
      // --screenshot without --frames: the first converged frame, then exit.
      bool converged = screenshotAtConvergence() && accumulated_ >= target_ && !drafting_;
      if ((options_.frames && presented_ >= options_.frames) || converged) {
        report();
        break;
      }
    }
    vkDeviceWaitIdle(ctx_.device());
    return validationFromEnvironment() == Validation::Fatal && ctx_.validationMessages()
               ? exitStatus(ErrorKind::Validation)
               : 0;
  }

 private:
  // The scene with the quality preset (if any) applied, and the precision the preset asks for.
  SceneDesc prepare(SceneDesc s) {
    if (!options_.preset.empty()) precision_ = applyQualityPreset(s, *parseQualityPreset(options_.preset));
    return s;
  }
  bool screenshotAtConvergence() const { return !options_.screenshot.empty() && !options_.frames; }
  bool overlayPending() const { return overlayFrames_ < (overlay_ && showHelp_ ? 2u : 1u); }

  // Scripted moves and resizes (automation and tests).
  bool scriptedMoves() {
    bool changed = false;
    if (presented_ < options_.orbitFrames && options_.orbitDegrees != 0) {
      controller_.orbit(-options_.orbitDegrees / 0.005 * (3.14159265358979 / 180.0), 0);
      changed = true;
    }
    if (options_.resizeAtFrame && presented_ == options_.resizeAtFrame && options_.resizeWidth && options_.resizeHeight)
      glfwSetWindowSize(window_.handle(), int(options_.resizeWidth), int(options_.resizeHeight));
    return changed;
  }

  // Mouse: orbit, pan; wheel: dolly; held keys: fly.
  bool pointerAndFlight(double dt) {
    GLFWwindow* window = window_.handle();
    bool changed = false;
    double x = 0, y = 0;
    glfwGetCursorPos(window, &x, &y);
    double dx = x - lastX_, dy = y - lastY_;
    lastX_ = x;
    lastY_ = y;
    auto held = [&](int key) { return glfwGetKey(window, key) == GLFW_PRESS; };
    bool shift = held(GLFW_KEY_LEFT_SHIFT) || held(GLFW_KEY_RIGHT_SHIFT);
    bool left = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    bool middle = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    if ((dx != 0 || dy != 0) && (left || middle)) {
      if (middle || shift) controller_.pan(dx, dy, fbh_);
      else controller_.orbit(dx, dy);
      changed = true;
    }
    WindowInput& input = window_.input();
    if (input.wheel != 0) {
      controller_.dolly(input.wheel);
      input.wheel = 0;
      changed = true;
    }
    glm::dvec3 flyDir(0);
    if (held(GLFW_KEY_W)) flyDir.z += 1;
    if (held(GLFW_KEY_S)) flyDir.z -= 1;
    if (held(GLFW_KEY_D)) flyDir.x += 1;
    if (held(GLFW_KEY_A)) flyDir.x -= 1;
    if (held(GLFW_KEY_E)) flyDir.y += 1;
    if (held(GLFW_KEY_Q)) flyDir.y -= 1;
    if (flyDir != glm::dvec3(0)) {
      controller_.fly(flyDir, dt);
      changed = true;
    }
    return changed;
  }

  // A one-shot key from the key callback; true when it moved the camera.
  bool keyPressed(int key) {
    switch (key) {
      case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(window_.handle(), GLFW_TRUE); return false;
      case GLFW_KEY_R: controller_.reset(fileCamera_, sceneBounds(scene_)); return true;
      case GLFW_KEY_F: controller_.frame(sceneBounds(scene_), double(fbw_) / double(fbh_)); return true;
      case GLFW_KEY_H:
        showHelp_ = !showHelp_;
        overlayFrames_ = 0;
        if (!overlay_) printKeys();
        return false;
      case GLFW_KEY_C: {
        const CameraDesc& c = controller_.camera();
        std::printf("\"camera\": { \"position\": [%.6g, %.6g, %.6g], \"look_at\": [%.6g, %.6g, %.6g], "
                    "\"up\": [%.6g, %.6g, %.6g], \"fov\": %.6g }\n",
                    c.position.x, c.position.y, c.position.z, c.lookAt.x, c.lookAt.y, c.lookAt.z, c.up.x, c.up.y,
                    c.up.z, c.fovY);
        std::fflush(stdout);
        return false;
      }
      case GLFW_KEY_P: snapshot(); return false;
      case GLFW_KEY_1:
      case GLFW_KEY_2:
      case GLFW_KEY_3:
      case GLFW_KEY_4:
        if (key - GLFW_KEY_0 != quality_) {
          quality_ = key - GLFW_KEY_0;
          target_ = targetSamples(quality_, scene_);
          needRebuild_ = true;
        }
        return false;
      default: return false;
    }
  }

  // P: the accumulated image, numbered so none is overwritten.
  void snapshot() {
    if (shown_.rgb.empty()) return;
    try {
      std::string path = numberedPath(options_.snapshot, snapshotNumber_);
      writeImage(path, shown_);
      std::fprintf(stderr, "vkmarch preview: wrote %s (%u samples)\n", path.c_str(), accumulated_);
    } catch (const Error& e) {
      std::fprintf(stderr, "vkmarch preview: %s\n", e.what());
    }
  }

  // Hot reload: the file is checked four times a second; a broken file keeps the last good scene.
  void reloadIfChanged() {
    if (options_.scene.empty() || sinceCheck_.ms() <= 250) return;
    sinceCheck_.restart();
    double mtime = modificationTime(options_.scene);
    if (mtime == lastMtime_) return;
    lastMtime_ = mtime;
    try {
      SceneDesc next = prepare(loadScene(options_.scene, options_.overrides));
      bool cameraEdited = next.camera.position != fileCamera_.position || next.camera.lookAt != fileCamera_.lookAt ||
                          next.camera.fovY != fileCamera_.fovY || next.camera.up != fileCamera_.up;
      CameraDesc keep = controller_.camera();
      scene_ = next;
      fileCamera_ = next.camera;
      controller_.reset(cameraEdited ? next.camera : keep, sceneBounds(scene_));
      target_ = targetSamples(quality_, scene_);
      needRebuild_ = true;
      status_.clear();
      std::fprintf(stderr, "vkmarch preview: reloaded %s\n", options_.scene.c_str());
    } catch (const Error& e) {
      status_ = e.what();
      std::fprintf(stderr, "vkmarch preview: reload failed, keeping the last good scene: %s\n", e.what());
    }
  }

  // Window size: false while minimised (it waits); a new size rebuilds the swapchain and renderers.
  bool fitWindow() {
    int nw = 0, nh = 0;
    window_.framebufferSize(nw, nh);
    if (nw == 0 || nh == 0) {
      glfwWaitEventsTimeout(0.1);
      return false;
    }
    if (nw != fbw_ || nh != fbh_) {
      fbw_ = nw;
      fbh_ = nh;
      swapchain_->recreate(uint32_t(fbw_), uint32_t(fbh_));
      std::fprintf(stderr, "vkmarch preview: swapchain recreated at %dx%d\n", fbw_, fbh_);
      needRebuild_ = true;
    }
    return true;
  }

  // The full renderer at the window's size and the draft: a quarter of the pixels, one sample,
  // one bounce, small Warn grids.
  void rebuild() {
    RenderSettings fullSettings;
    fullSettings.width = uint32_t(fbw_);
    fullSettings.height = uint32_t(fbh_);
    fullSettings.samplesPerPixel = target_;
    fullSettings.precision = precision_;
    full_ = std::make_unique<Renderer>(ctx_, scene_, fullSettings);
    RenderSettings draftSettings = fullSettings;
    draftSettings.width = std::max(1, fbw_ / 2);
    draftSettings.height = std::max(1, fbh_ / 2);
    draftSettings.samplesPerPixel = 1;
    draft_ = std::make_unique<Renderer>(ctx_, draftScene(scene_), draftSettings);
    accumulated_ = 0;
    needRebuild_ = false;
  }

  // A draft while the camera moves, then one more sample a frame; false when converged and
  // nothing needs presenting.
  bool renderStep() {
    Stopwatch watch;
    SceneDesc view = scene_;
    view.camera = controller_.camera();
    drafting_ = moved_ && sinceMove_.ms() < 150;
    if (drafting_ || (moved_ && accumulated_ == 0)) {
      if (!draft_->update(draftScene(view)) || !full_->update(view)) rebuild();
      shown_ = draft_->render();
      accumulated_ = 0;
      moved_ = drafting_;
      ++draftFrames_;
      draftSeconds_ += watch.ms() * 1e-3;
      refineStart_ = -1;
      convergedAfter_ = -1;
    } else if (accumulated_ < target_) {
      if (accumulated_ == 0 && !full_->update(view)) rebuild();
      if (refineStart_ < 0) refineStart_ = clock_.ms() * 1e-3;
      shown_ = full_->renderSamples(accumulated_, accumulated_ + 1);
      ++accumulated_;
      if (accumulated_ == target_) convergedAfter_ = clock_.ms() * 1e-3 - refineStart_;
    } else if (!options_.frames && !(screenshotAtConvergence() && presented_ > 0) && !overlayPending()) {
      return false;
    }
    return true;
  }

  // The shown image, with the help and status over it while H has it on.
  void present() {
    encode(shown_, uint32_t(fbw_), uint32_t(fbh_), swapchain_->bgr(), srgb_, pixels_);
    Swapchain::Overlay drawOverlay;
    if (overlay_ && showHelp_) {
      char line[2][512];
      std::snprintf(line[0], sizeof line[0], "%s | %s", scene_.file.empty() ? "built-in scene" : scene_.file.c_str(),
                    ctx_.info().name.c_str());
      std::snprintf(line[1], sizeof line[1], "last frame %.0f ms (%.1f fps) | %u/%u samples | %s | quality %d",
                    frameMs_, frameMs_ > 0 ? 1e3 / frameMs_ : 0.0, accumulated_, target_,
                    drafting_ ? "draft (moving)" : accumulated_ >= target_ ? "converged" : "refining", quality_);
      std::vector<std::string> state = {line[0], line[1]};
      if (!status_.empty()) state.push_back("reload failed: " + status_);
      overlay_->build(kKeys, state);
      drawOverlay = [this](VkCommandBuffer cmd, uint32_t index) { overlay_->record(cmd, index); };
    }
    ++overlayFrames_;
    if (!swapchain_->present(pixels_, uint32_t(fbw_), uint32_t(fbh_), drawOverlay))
      std::fprintf(stderr, "vkmarch preview: swapchain recreated\n");
    ++presented_;
  }

  void updateTitle(double now) {
    ++fpsFrames_;
    if (now - fpsTime_ >= 1.0) {
      fps_ = fpsFrames_ / (now - fpsTime_);
      fpsFrames_ = 0;
      fpsTime_ = now;
    }
    char title[512];
    std::snprintf(title, sizeof title, "vkmarch preview | %s | %.1f fps, %.0f ms | %u/%u samples | %s q%d | %s%s%s",
                  scene_.file.c_str(), fps_, frameMs_, accumulated_, target_, drafting_ ? "draft" : "refining",
                  quality_, ctx_.info().name.c_str(), showHelp_ ? "" : " | H: help",
                  status_.empty() ? "" : (" | ERROR: " + status_).c_str());
    glfwSetWindowTitle(window_.handle(), title);
  }

  // The scripted run's end: the screenshot, and how drafting and converging went.
  void report() {
    if (!options_.screenshot.empty()) {
      writeScreenshot(options_.screenshot, pixels_, uint32_t(fbw_), uint32_t(fbh_), swapchain_->bgr());
      std::fprintf(stderr, "vkmarch preview: %u frames, %u samples accumulated, wrote %s (%dx%d)\n", presented_,
                   accumulated_, options_.screenshot.c_str(), fbw_, fbh_);
    }
    if (draftFrames_)
      std::fprintf(stderr, "vkmarch preview: %u draft frames while moving at %.1f fps (%.0f ms each)\n", draftFrames_,
                   draftFrames_ / std::max(draftSeconds_, 1e-9), 1e3 * draftSeconds_ / draftFrames_);
    if (convergedAfter_ >= 0)
      std::fprintf(stderr, "vkmarch preview: converged to %u samples %.2f s after the camera stopped\n", target_,
                   convergedAfter_);
  }

  const PreviewOptions& options_;
  PreviewWindow& window_;
  const Context& ctx_;
  Precision precision_ = Precision::Float;
  SceneDesc scene_;
  CameraDesc fileCamera_;
  int fbw_ = 0, fbh_ = 0;
  std::unique_ptr<Swapchain> swapchain_;
  std::unique_ptr<HelpOverlay> overlay_;
  CameraController controller_;
  std::unique_ptr<Renderer> full_, draft_;
  SrgbEncoder srgb_;
  std::vector<uint8_t> pixels_;
  RenderedImage shown_;
  int quality_ = 3;
  uint32_t accumulated_ = 0, target_ = 1, presented_ = 0, snapshotNumber_ = 1;
  bool needRebuild_ = true, showHelp_ = false, moved_ = false, drafting_ = false;
  // Frames presented since H was last pressed: a converged view is presented again for a toggle,
  // twice for a shown overlay (imgui sizes a new window on its first frame and draws it on the next).
  uint32_t overlayFrames_ = 0;
  std::string status_;  // a reload error, shown in the title until the scene loads again
  double lastMtime_ = 0;
  Stopwatch clock_, sinceMove_, sinceCheck_;
  double lastFrameTime_ = 0, fpsTime_ = 0, fps_ = 0, frameMs_ = 0;
  uint32_t fpsFrames_ = 0;
  double lastX_ = 0, lastY_ = 0;
  // For the closing report: draft frames and their time; when the last movement's refinement ended.
  uint32_t draftFrames_ = 0;
  double draftSeconds_ = 0, refineStart_ = -1, convergedAfter_ = -1;
};

}  // namespace

int runPreview(const PreviewOptions& options) {
  checkOutputPath(options.snapshot);
  if (!options.screenshot.empty()) checkOutputPath(options.screenshot);
  // The window: the scene's size fitted into 960x540 unless given (the scene is read first, so a
  // broken file fails before a window opens).
  SceneDesc scene = loadSceneOrDefault(options.scene, options.overrides);
  uint32_t w = options.width, h = options.height;
  if (!w || !h) {
    double fit = std::min({1.0, 960.0 / scene.width, 540.0 / scene.height});
    w = std::max(1u, uint32_t(scene.width * fit));
    h = std::max(1u, uint32_t(scene.height * fit));
  }
  PreviewWindow window(w, h, options.device);
  PreviewSession session(options, std::move(scene), window);
  return session.run();
}

}  // namespace vkm
