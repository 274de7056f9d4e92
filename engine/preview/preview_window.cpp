#include "preview/preview_window.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "core/error.h"
#include "vulkan/check.h"
#include "vulkan/context.h"

namespace vkm {

PreviewWindow::PreviewWindow(uint32_t width, uint32_t height, const DeviceChoice& device) {
  if (!glfwInit())
    fail(ErrorKind::Device, "vkmarch preview needs a display (set DISPLAY or WAYLAND_DISPLAY, or run under "
                            "xvfb-run); for headless work use vkmarch render or vkmarch batch");
  try {
    if (!glfwVulkanSupported()) fail(ErrorKind::Device, "GLFW finds no Vulkan loader for windows on this display");
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    window_ = glfwCreateWindow(int(width), int(height), "vkmarch preview", nullptr, nullptr);
    if (!window_) fail(ErrorKind::Device, "could not create a window on this display");
    glfwSetWindowUserPointer(window_, &input_);
    glfwSetScrollCallback(window_, [](GLFWwindow* win, double, double dy) {
      static_cast<WindowInput*>(glfwGetWindowUserPointer(win))->wheel += dy;
    });
    glfwSetKeyCallback(window_, [](GLFWwindow* win, int key, int, int action, int) {
      if (action == GLFW_PRESS) static_cast<WindowInput*>(glfwGetWindowUserPointer(win))->presses.push_back(key);
    });

    ContextOptions options;
    options.device = device;
    options.validation = validationFromEnvironment();
    uint32_t extensionCount = 0;
    const char** extensions = glfwGetRequiredInstanceExtensions(&extensionCount);
    options.instanceExtensions.assign(extensions, extensions + extensionCount);
    options.deviceExtensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
    options.queueFamilyFilter = [](VkInstance instance, VkPhysicalDevice gpu, uint32_t family) {
      return glfwGetPhysicalDevicePresentationSupport(instance, gpu, family) == GLFW_TRUE;
    };
    ctx_ = std::make_unique<Context>(options);
    VKM_CHECK(glfwCreateWindowSurface(ctx_->instance(), window_, nullptr, &surface_));
    VkBool32 canPresent = VK_FALSE;
    VKM_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx_->physicalDevice(), ctx_->queueFamily(), surface_, &canPresent));
    if (!canPresent) fail(ErrorKind::Device, ctx_->info().name + " cannot present to this window");
  } catch (...) {
    release();
    throw;
  }
}

PreviewWindow::~PreviewWindow() { release(); }

void PreviewWindow::release() {
  if (surface_) vkDestroySurfaceKHR(ctx_->instance(), surface_, nullptr);
  surface_ = VK_NULL_HANDLE;
  ctx_.reset();
  if (window_) glfwDestroyWindow(window_);
  window_ = nullptr;
  glfwTerminate();  // once: release runs from the destructor or a failed constructor, never both
}

void PreviewWindow::framebufferSize(int& width, int& height) const { glfwGetFramebufferSize(window_, &width, &height); }

}  // namespace vkm
