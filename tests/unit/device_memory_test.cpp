// Buffers of a CPU device past 4 MB live in host memory vkmarch allocates and imports
// (VK_EXT_external_memory_host, 2 MB aligned): the device reads and writes that
// memory like its own, under validation.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "support/gpu_test.h"
#include "vulkan/resources.h"

namespace vkm::test {
namespace {

class DeviceMemoryTest : public ValidationGuard {};

TEST_F(DeviceMemoryTest, ImportedHostMemoryIsTheDevicesMemory) {
  if (!gpu().info().hostPointerAlignment) GTEST_SKIP() << gpu().info().name << " imports no host memory";
  constexpr VkDeviceSize kBytes = VkDeviceSize(9) << 20;  // past the 4 MB threshold, not a whole 2 MB page count
  VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                             VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  Buffer source(gpu(), kBytes, usage, MemoryUse::Upload, "imported source");
  Buffer target(gpu(), kBytes, usage, MemoryUse::Readback, "imported target");
  Buffer small(gpu(), 4096, usage, MemoryUse::Readback, "driver memory");
  // Imported memory starts on a 2 MB boundary (the driver's own pages are its file's).
  EXPECT_EQ(reinterpret_cast<uintptr_t>(source.mapped()) % (uintptr_t(2) << 20), 0u);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(target.mapped()) % (uintptr_t(2) << 20), 0u);

  const size_t words = kBytes / 4;
  std::vector<uint32_t> pattern(words);
  for (size_t i = 0; i < words; ++i) pattern[i] = uint32_t(i * 2654435761u);
  source.write(pattern.data(), kBytes);
  gpu().submitAndWait([&](VkCommandBuffer cmd) {
    VkBufferCopy all{0, 0, kBytes};
    vkCmdCopyBuffer(cmd, source.handle(), target.handle(), 1, &all);
    VkBufferCopy last{kBytes - 4096, 0, 4096};  // the tail past the last whole 2 MB page
    vkCmdCopyBuffer(cmd, source.handle(), small.handle(), 1, &last);
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &barrier, 0,
                         nullptr, 0, nullptr);
    vkCmdFillBuffer(cmd, target.handle(), 4096, 4096, 0xdeadbeefu);  // a device write over the copy
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0, nullptr,
                         0, nullptr);
  });
  target.invalidate();
  small.invalidate();
  const auto* got = static_cast<const uint32_t*>(target.mapped());
  for (size_t i = 0; i < words; ++i) {
    uint32_t want = i >= 1024 && i < 2048 ? 0xdeadbeefu : pattern[i];
    ASSERT_EQ(got[i], want) << "word " << i;
  }
  EXPECT_EQ(std::memcmp(small.mapped(), pattern.data() + words - 1024, 4096), 0);
}

}  // namespace
}  // namespace vkm::test
