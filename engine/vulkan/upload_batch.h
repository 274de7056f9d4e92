#pragma once
// Buffers the host fills once, written where they will be read when it can: on CPU devices and
// integrated GPUs (one memory), into the buffer's own mapping, so no byte is copied twice; on
// discrete GPUs, into host-visible staging buffers copied to device-local ones on the queue, in
// one submission for the whole batch (finish()).
#include <span>
#include <string>
#include <vector>

#include "vulkan/resources.h"

namespace vkm {

enum class UploadPath {
  Auto,     // in place on CPU and integrated devices, staged elsewhere
  InPlace,  // always into the buffer's own mapping
  Staged,   // always through a staging buffer (tests force it on CPU devices)
};

class UploadBatch {
 public:
  explicit UploadBatch(const Context& ctx, UploadPath path = UploadPath::Auto);

  // Creates `target` (at least 64 bytes; `usage` gains what the path needs) and returns where the
  // host writes its first `size` bytes, until finish(). `target` stays where it is until then.
  std::span<std::byte> add(Buffer& target, VkDeviceSize size, VkBufferUsageFlags usage, const std::string& name);
  // Makes every write visible to the device (flushes; copies staged bytes, with a barrier before
  // any later command reads them), then frees the staging buffers.
  void finish();
  bool staged() const { return staged_; }

 private:
  struct Copy {
    Buffer staging;
    const Buffer* target;
    VkDeviceSize size;
  };
  const Context& ctx_;
  bool staged_;
  std::vector<Buffer*> inPlace_;
  std::vector<Copy> copies_;
};

}  // namespace vkm
