#include "vulkan/upload_batch.h"

#include <algorithm>

#include "vulkan/context.h"

namespace vkm {

UploadBatch::UploadBatch(const Context& ctx, UploadPath path)
    : ctx_(ctx),
      staged_(path == UploadPath::Staged ||
              (path == UploadPath::Auto && !ctx.info().isCpu() &&
               ctx.info().type != VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU)) {}

std::span<std::byte> UploadBatch::add(Buffer& target, VkDeviceSize size, VkBufferUsageFlags usage,
                                      const std::string& name) {
  VkDeviceSize bytes = std::max<VkDeviceSize>(size, 64);
  if (!staged_) {
    target = Buffer(ctx_, bytes, usage, MemoryUse::Upload, name);
    inPlace_.push_back(&target);
    return {static_cast<std::byte*>(target.mapped()), size};
  }
  target = Buffer(ctx_, bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Device, name);
  Buffer staging(ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload, name + " (staging)");
  std::span<std::byte> out{static_cast<std::byte*>(staging.mapped()), size};
  copies_.push_back({std::move(staging), &target, size});
  return out;
}

void UploadBatch::finish() {
  for (Buffer* b : inPlace_) b->flush();
  inPlace_.clear();
  if (copies_.empty()) return;
  for (Copy& c : copies_) c.staging.flush();
  ctx_.submitAndWait([&](VkCommandBuffer cmd) {
    for (const Copy& c : copies_) {
      if (!c.size) continue;
      VkBufferCopy region{0, 0, c.size};
      vkCmdCopyBuffer(cmd, c.staging.handle(), c.target->handle(), 1, &region);
    }
    // Copies before every later read, in this submission's successors on the queue too.
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 1, &barrier, 0,
                         nullptr, 0, nullptr);
  });
  copies_.clear();
}

}  // namespace vkm
