#pragma once
// The preview's on-screen help and status (H toggles it): a Dear ImGui window drawn with imgui's
// Vulkan backend over the presented image, in a render pass on the swapchain image after the
// pixels are copied in. It takes no input; the preview's own callbacks keep every key.
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

struct GLFWwindow;

namespace vkm {

class Context;
class Swapchain;

class HelpOverlay {
 public:
  HelpOverlay(const Context& ctx, GLFWwindow* window, const Swapchain& swapchain);
  ~HelpOverlay();
  HelpOverlay(const HelpOverlay&) = delete;
  HelpOverlay& operator=(const HelpOverlay&) = delete;

  // Lays out this frame's overlay: `keys` (the help, one line each) under a rule, then `status`.
  void build(const std::vector<std::string>& keys, const std::vector<std::string>& status);
  // Records the overlay onto swapchain image `index` (in TRANSFER_DST_OPTIMAL, its pixels written
  // by a transfer just before), leaving it in PRESENT_SRC_KHR.
  void record(VkCommandBuffer cmd, uint32_t index);

 private:
  void createTargets();  // image views and framebuffers of the swapchain's current images
  void destroyTargets();
  void release();

  const Context& ctx_;
  const Swapchain& swapchain_;
  VkRenderPass renderPass_ = VK_NULL_HANDLE;
  VkDescriptorPool descriptorPool_ = VK_NULL_HANDLE;
  std::vector<VkImageView> views_;
  std::vector<VkFramebuffer> framebuffers_;
  uint32_t targetsFor_ = ~0u;  // the swapchain generation the targets were made for
  bool backendReady_ = false, glfwReady_ = false;
};

}  // namespace vkm
