#pragma once
// Move-only owners of buffers, images and query pools. Each borrows the Context, which outlives it.
#include <vulkan/vulkan.h>

#include <cstring>
#include <span>
#include <string>
#include <utility>

namespace vkm {

class Context;

enum class MemoryUse {
  Upload,    // written by the host, read by shaders (host-visible; device-local where that exists)
  Readback,  // written by the device, read by the host (host-visible, cached where possible)
  Device,    // device only
};

class Buffer {
 public:
  Buffer() = default;
  Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use, const std::string& name);
  ~Buffer() { reset(); }
  Buffer(Buffer&& o) noexcept { *this = std::move(o); }
  Buffer& operator=(Buffer&& o) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return mapped_; }
  // The buffer's device address (usage with VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT), else 0.
  VkDeviceAddress deviceAddress() const { return address_; }
  // Copies bytes into a mapped buffer and makes them visible to the device.
  void write(const void* data, size_t bytes, size_t offset = 0);
  // Makes host writes through mapped() visible to the device.
  void flush();
  // Makes device writes visible to the host before reading mapped().
  void invalidate();
  template <typename T>
  void write(std::span<const T> items) { write(items.data(), items.size_bytes()); }

 private:
  void reset();
  const Context* ctx_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
  void* host_ = nullptr;  // the host memory memory_ was imported from (CPU devices), else null
  size_t hostBytes_ = 0;
  VkDeviceAddress address_ = 0;
  bool coherent_ = false;
};

class Image {
 public:
  Image() = default;
  Image(const Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
        const std::string& name);
  ~Image() { reset(); }
  Image(Image&& o) noexcept { *this = std::move(o); }
  Image& operator=(Image&& o) noexcept;
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }

 private:
  void reset();
  const Context* ctx_ = nullptr;
  VkImage image_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  uint32_t width_ = 0, height_ = 0;
};

// A typed view of a buffer's bytes [offset, offset + range) for texel-buffer descriptors.
class BufferView {
 public:
  BufferView() = default;
  BufferView(const Context& ctx, const Buffer& buffer, VkFormat format, VkDeviceSize offset, VkDeviceSize range,
             const std::string& name);
  ~BufferView() { reset(); }
  BufferView(BufferView&& o) noexcept { *this = std::move(o); }
  BufferView& operator=(BufferView&& o) noexcept;
  BufferView(const BufferView&) = delete;
  BufferView& operator=(const BufferView&) = delete;

  VkBufferView handle() const { return view_; }

 private:
  void reset();
  const Context* ctx_ = nullptr;
  VkBufferView view_ = VK_NULL_HANDLE;
};

// A pool of timestamp queries; results in nanoseconds.
class TimestampPool {
 public:
  TimestampPool() = default;
  TimestampPool(const Context& ctx, uint32_t count);
  ~TimestampPool() { reset(); }
  TimestampPool(TimestampPool&& o) noexcept { *this = std::move(o); }
  TimestampPool& operator=(TimestampPool&& o) noexcept;
  TimestampPool(const TimestampPool&) = delete;
  TimestampPool& operator=(const TimestampPool&) = delete;

  VkQueryPool handle() const { return pool_; }
  bool valid() const { return pool_ != VK_NULL_HANDLE; }
  // Nanoseconds between queries `first` and `second` (both written and complete).
  double elapsedNs(uint32_t first, uint32_t second) const;

 private:
  void reset();
  const Context* ctx_ = nullptr;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t count_ = 0;
};

}  // namespace vkm
