#include "preview/swapchain.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "vulkan/check.h"
#include "vulkan/context.h"

namespace vkm {

Swapchain::Swapchain(const Context& ctx, VkSurfaceKHR surface, uint32_t width, uint32_t height)
    : ctx_(ctx), surface_(surface) {
  VkSemaphoreCreateInfo semaphoreInfo{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VKM_CHECK(vkCreateSemaphore(ctx.device(), &semaphoreInfo, nullptr, &acquired_));
  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  fenceInfo.flags = VK_FENCE_CREATE_SIGNALED_BIT;
  VKM_CHECK(vkCreateFence(ctx.device(), &fenceInfo, nullptr, &fence_));
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = ctx.commandPool();
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VKM_CHECK(vkAllocateCommandBuffers(ctx.device(), &alloc, &cmd_));
  create(width, height);
}

Swapchain::~Swapchain() {
  vkDeviceWaitIdle(ctx_.device());
  destroy();
  vkFreeCommandBuffers(ctx_.device(), ctx_.commandPool(), 1, &cmd_);
  vkDestroyFence(ctx_.device(), fence_, nullptr);
  vkDestroySemaphore(ctx_.device(), acquired_, nullptr);
}

void Swapchain::create(uint32_t width, uint32_t height) {
  VkPhysicalDevice gpu = ctx_.physicalDevice();
  VkSurfaceCapabilitiesKHR caps;
  VKM_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(gpu, surface_, &caps));
  if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
    fail(ErrorKind::Device, "the window surface does not accept transfers into its images");
  uint32_t count = 0;
  VKM_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(gpu, surface_, &count, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(count);
  VKM_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(gpu, surface_, &count, formats.data()));
  // 8-bit RGBA in either byte order; the bytes we copy are already sRGB-encoded, which both the
  // UNORM and the SRGB formats of an sRGB-nonlinear surface display as intended.
  VkSurfaceFormatKHR chosen{};
  bool found = false;
  for (const VkSurfaceFormatKHR& f : formats)
    if (!found && (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM ||
                   f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB)) {
      chosen = f;
      found = true;
    }
  if (!found) fail(ErrorKind::Device, "the window surface offers no 8-bit RGBA format");
  bgr_ = chosen.format == VK_FORMAT_B8G8R8A8_UNORM || chosen.format == VK_FORMAT_B8G8R8A8_SRGB;
  extent_ = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : VkExtent2D{width, height};
  extent_.width = std::clamp(extent_.width, caps.minImageExtent.width, caps.maxImageExtent.width);
  extent_.height = std::clamp(extent_.height, caps.minImageExtent.height, caps.maxImageExtent.height);

  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface_;
  info.minImageCount = std::max(caps.minImageCount, 2u);
  if (caps.maxImageCount) info.minImageCount = std::min(info.minImageCount, caps.maxImageCount);
  info.imageFormat = chosen.format;
  info.imageColorSpace = chosen.colorSpace;
  info.imageExtent = extent_;
  info.imageArrayLayers = 1;
  drawable_ = caps.supportedUsageFlags & VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  info.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | (drawable_ ? VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT : 0);
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  info.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always available
  info.clipped = VK_TRUE;
  VKM_CHECK(vkCreateSwapchainKHR(ctx_.device(), &info, nullptr, &swapchain_));
  format_ = chosen.format;
  minImageCount_ = info.minImageCount;
  VKM_CHECK(vkGetSwapchainImagesKHR(ctx_.device(), swapchain_, &count, nullptr));
  images_.resize(count);
  VKM_CHECK(vkGetSwapchainImagesKHR(ctx_.device(), swapchain_, &count, images_.data()));
  VkSemaphoreCreateInfo semaphoreInfo{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  rendered_.resize(count);
  for (VkSemaphore& s : rendered_) VKM_CHECK(vkCreateSemaphore(ctx_.device(), &semaphoreInfo, nullptr, &s));
  staging_ = Buffer(ctx_, size_t(extent_.width) * extent_.height * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    MemoryUse::Upload, "present staging");
}

void Swapchain::destroy() {
  staging_ = Buffer();
  for (VkSemaphore s : rendered_) vkDestroySemaphore(ctx_.device(), s, nullptr);
  rendered_.clear();
  if (swapchain_) vkDestroySwapchainKHR(ctx_.device(), swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
  images_.clear();
}

void Swapchain::recreate(uint32_t width, uint32_t height) {
  VKM_CHECK(vkDeviceWaitIdle(ctx_.device()));
  destroy();
  create(width, height);
  ++recreations_;
}

// Records the staged pixels' copy into swapchain image `index`, then the overlay (which moves
// the image to present layout) or the barrier to it.
void Swapchain::recordCopy(uint32_t index, const Overlay& overlay) {
  VKM_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VKM_CHECK(vkBeginCommandBuffer(cmd_, &begin));
  VkImageMemoryBarrier toCopy{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  toCopy.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  toCopy.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  toCopy.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  toCopy.srcQueueFamilyIndex = toCopy.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  toCopy.image = images_[index];
  toCopy.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                       nullptr, 1, &toCopy);
  VkBufferImageCopy copy{};
  copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.imageExtent = {extent_.width, extent_.height, 1};
  vkCmdCopyBufferToImage(cmd_, staging_.handle(), images_[index], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
  if (overlay) {
    overlay(cmd_, index);
  } else {
    VkImageMemoryBarrier toPresent = toCopy;
    toPresent.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    toPresent.dstAccessMask = 0;
    toPresent.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    toPresent.newLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0, 0, nullptr,
                         0, nullptr, 1, &toPresent);
  }
  VKM_CHECK(vkEndCommandBuffer(cmd_));

}

// Submits the recorded copy (after the acquire, before the present) and presents image `index`.
VkResult Swapchain::submitAndPresent(uint32_t index) {
  VkPipelineStageFlags wait = VK_PIPELINE_STAGE_TRANSFER_BIT;
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &acquired_;
  submit.pWaitDstStageMask = &wait;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd_;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &rendered_[index];
  VKM_CHECK(vkQueueSubmit(ctx_.queue(), 1, &submit, fence_));
  VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &rendered_[index];
  present.swapchainCount = 1;
  present.pSwapchains = &swapchain_;
  present.pImageIndices = &index;
  return vkQueuePresentKHR(ctx_.queue(), &present);
}

bool Swapchain::present(const std::vector<uint8_t>& pixels, uint32_t width, uint32_t height, const Overlay& overlay) {
  if (width != extent_.width || height != extent_.height) {
    recreate(width, height);
    return false;
  }
  VKM_CHECK(vkWaitForFences(ctx_.device(), 1, &fence_, VK_TRUE, UINT64_MAX));
  uint32_t index = 0;
  VkResult acquired = vkAcquireNextImageKHR(ctx_.device(), swapchain_, UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
    recreate(width, height);
    return false;
  }
  if (acquired != VK_SUBOPTIMAL_KHR) VKM_CHECK(acquired);
  VKM_CHECK(vkResetFences(ctx_.device(), 1, &fence_));
  staging_.write(pixels.data(), std::min(pixels.size(), size_t(staging_.size())));

  recordCopy(index, overlay);
  VkResult presented = submitAndPresent(index);
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) {
    recreate(width, height);
    return false;
  }
  VKM_CHECK(presented);
  return true;
}

}  // namespace vkm
