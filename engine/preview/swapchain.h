#pragma once
// A Vulkan swapchain on a window surface that shows 8-bit sRGB pixels prepared on the host: each
// frame is copied from a staging buffer into the acquired image and presented. Recreated when the
// window's size changes or the swapchain goes out of date.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "vulkan/resources.h"

namespace vkm {

class Context;

class Swapchain {
 public:
  Swapchain(const Context& ctx, VkSurfaceKHR surface, uint32_t width, uint32_t height);
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  uint32_t width() const { return extent_.width; }
  uint32_t height() const { return extent_.height; }
  bool bgr() const { return bgr_; }  // byte order of the images: B, G, R, A
  uint32_t recreations() const { return recreations_; }
  VkFormat format() const { return format_; }
  const std::vector<VkImage>& images() const { return images_; }
  uint32_t minImageCount() const { return minImageCount_; }
  bool drawable() const { return drawable_; }  // the images can be colour attachments (an overlay)

  // Records more work onto the acquired image: `index` in TRANSFER_DST_OPTIMAL with the pixels
  // written; it must leave the image in PRESENT_SRC_KHR.
  using Overlay = std::function<void(VkCommandBuffer cmd, uint32_t index)>;

  // Presents `rgba` (width() x height() x 4 bytes, sRGB-encoded, in the images' byte order), with
  // `overlay` drawn over it when given. Returns false when the swapchain had to be recreated for
  // `width` x `height` instead.
  bool present(const std::vector<uint8_t>& pixels, uint32_t width, uint32_t height, const Overlay& overlay = {});
  void recreate(uint32_t width, uint32_t height);

 private:
  void recordCopy(uint32_t index, const Overlay& overlay);
  VkResult submitAndPresent(uint32_t index);
  void create(uint32_t width, uint32_t height);
  void destroy();

  const Context& ctx_;
  VkSurfaceKHR surface_;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkExtent2D extent_{};
  bool bgr_ = true;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  uint32_t minImageCount_ = 2;
  bool drawable_ = false;
  std::vector<VkImage> images_;
  Buffer staging_;
  VkSemaphore acquired_ = VK_NULL_HANDLE;
  std::vector<VkSemaphore> rendered_;  // one per image: a present may still wait on the last one
  VkFence fence_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  uint32_t recreations_ = 0;
};

}  // namespace vkm
