#pragma once
// The preview's window: GLFW (initialised for the window's lifetime), a Vulkan context on a device
// and queue that can present to it, the window's surface, and the input its callbacks collect.
#include <vulkan/vulkan.h>

#include <memory>
#include <string>
#include <vector>

#include "vulkan/context.h"

struct GLFWwindow;

namespace vkm {

class Context;

// What the callbacks collect between frames: GLFW delivers every event at the next poll, so a key
// tapped while a 300 ms frame renders is still seen (polling key states would miss it).
struct WindowInput {
  double wheel = 0;
  std::vector<int> presses;  // one-shot keys pressed since the last frame, in order
};

class PreviewWindow {
 public:
  // Throws Error(Device) without a display, a Vulkan loader for it, or a device that presents.
  PreviewWindow(uint32_t width, uint32_t height, const DeviceChoice& device);
  ~PreviewWindow();
  PreviewWindow(const PreviewWindow&) = delete;
  PreviewWindow& operator=(const PreviewWindow&) = delete;

  GLFWwindow* handle() const { return window_; }
  const Context& context() const { return *ctx_; }
  VkSurfaceKHR surface() const { return surface_; }
  WindowInput& input() { return input_; }
  void framebufferSize(int& width, int& height) const;

 private:
  void release();

  GLFWwindow* window_ = nullptr;
  std::unique_ptr<Context> ctx_;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  WindowInput input_;
};

}  // namespace vkm
