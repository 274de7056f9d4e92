#include "vulkan/resources.h"

#include <vector>

#include "core/large_array.h"
#include "vulkan/check.h"
#include "vulkan/context.h"

namespace vkm {
namespace {

VkDeviceMemory allocate(const Context& ctx, VkMemoryRequirements req, VkMemoryPropertyFlags required,
                        VkMemoryPropertyFlags preferred, uint32_t* typeIndex, bool deviceAddress = false,
                        const VkImportMemoryHostPointerInfoEXT* import = nullptr) {
  *typeIndex = ctx.findMemoryType(req.memoryTypeBits, required, preferred);
  VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
  flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
  flags.pNext = import;
  info.pNext = deviceAddress ? static_cast<const void*>(&flags) : import;
  info.allocationSize = req.size;
  info.memoryTypeIndex = *typeIndex;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VKM_CHECK(vkAllocateMemory(ctx.device(), &info, nullptr, &memory));
  return memory;
}

// A CPU device's buffers of this size or more live in memory vkmarch allocates and imports
// (VK_EXT_external_memory_host): anonymous memory (core/large_array.h), cheaper to fault in than
// lavapipe's own, a shared memory file (64 MB: 30-39 ms against 52-62 ms). The large arrays' own
// threshold, so the memory is always 2 MB aligned, as the import's alignment needs.
constexpr VkDeviceSize kHostMemoryMinBytes = kLargeArrayMinBytes;

}  // namespace

Buffer::Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use,
               const std::string& name)
    : ctx_(&ctx), size_(size) {
  const uint64_t hostAlignment = ctx.info().hostPointerAlignment;
  const bool hostMemory = hostAlignment && size >= kHostMemoryMinBytes;
  VkExternalMemoryBufferCreateInfo external{VK_STRUCTURE_TYPE_EXTERNAL_MEMORY_BUFFER_CREATE_INFO};
  external.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.pNext = hostMemory ? &external : nullptr;
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VKM_CHECK(vkCreateBuffer(ctx.device(), &info, nullptr, &buffer_));
  ctx.setName(reinterpret_cast<uint64_t>(buffer_), VK_OBJECT_TYPE_BUFFER, name);
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device(), buffer_, &req);
  VkMemoryPropertyFlags required = 0, preferred = 0;
  switch (use) {
    case MemoryUse::Upload:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
      preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      break;
    case MemoryUse::Readback:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
      preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      break;
    case MemoryUse::Device:
      preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
      break;
  }
  uint32_t typeIndex = 0;
  try {
    bool addressable = usage & VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
    VkImportMemoryHostPointerInfoEXT import{VK_STRUCTURE_TYPE_IMPORT_MEMORY_HOST_POINTER_INFO_EXT};
    if (hostMemory) {
      req.size = (req.size + hostAlignment - 1) / hostAlignment * hostAlignment;
      host_ = allocateLargeArray(req.size);  // 2 MB aligned
      hostBytes_ = req.size;
      req.memoryTypeBits &= ctx.hostPointerMemoryTypes(host_);
      import.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
      import.pHostPointer = host_;
    }
    memory_ = allocate(ctx, req, required, preferred, &typeIndex, addressable, hostMemory ? &import : nullptr);
    VKM_CHECK(vkBindBufferMemory(ctx.device(), buffer_, memory_, 0));
    if (addressable) {
      VkBufferDeviceAddressInfo addressInfo{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
      addressInfo.buffer = buffer_;
      address_ = vkGetBufferDeviceAddress(ctx.device(), &addressInfo);
    }
    VkPhysicalDeviceMemoryProperties props;
    vkGetPhysicalDeviceMemoryProperties(ctx.physicalDevice(), &props);
    VkMemoryPropertyFlags flags = props.memoryTypes[typeIndex].propertyFlags;
    coherent_ = flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    if (flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) VKM_CHECK(vkMapMemory(ctx.device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));
  } catch (...) {
    reset();
    throw;
  }
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    reset();
    ctx_ = std::exchange(o.ctx_, nullptr);
    buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
    address_ = std::exchange(o.address_, 0);
    size_ = std::exchange(o.size_, 0);
    mapped_ = std::exchange(o.mapped_, nullptr);
    host_ = std::exchange(o.host_, nullptr);
    hostBytes_ = std::exchange(o.hostBytes_, 0);
    coherent_ = std::exchange(o.coherent_, false);
  }
  return *this;
}

void Buffer::write(const void* data, size_t bytes, size_t offset) {
  std::memcpy(static_cast<char*>(mapped_) + offset, data, bytes);
  flush();
}

void Buffer::flush() {
  if (!coherent_) {
    VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
    range.memory = memory_;
    range.size = VK_WHOLE_SIZE;
    VKM_CHECK(vkFlushMappedMemoryRanges(ctx_->device(), 1, &range));
  }
}

void Buffer::invalidate() {
  if (coherent_) return;
  VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
  range.memory = memory_;
  range.size = VK_WHOLE_SIZE;
  VKM_CHECK(vkInvalidateMappedMemoryRanges(ctx_->device(), 1, &range));
}

void Buffer::reset() {
  if (!ctx_) return;
  if (buffer_) vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
  if (memory_) vkFreeMemory(ctx_->device(), memory_, nullptr);
  if (host_) freeLargeArray(host_, hostBytes_);  // after the memory imported from it
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = nullptr;
  host_ = nullptr;
  hostBytes_ = 0;
  ctx_ = nullptr;
}

Image::Image(const Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
             const std::string& name)
    : ctx_(&ctx), width_(width), height_(height) {
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  try {
    VKM_CHECK(vkCreateImage(ctx.device(), &info, nullptr, &image_));
    ctx.setName(reinterpret_cast<uint64_t>(image_), VK_OBJECT_TYPE_IMAGE, name);
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device(), image_, &req);
    uint32_t typeIndex = 0;
    memory_ = allocate(ctx, req, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, &typeIndex);
    VKM_CHECK(vkBindImageMemory(ctx.device(), image_, memory_, 0));
    VkImageViewCreateInfo viewInfo{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    viewInfo.image = image_;
    viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
    viewInfo.format = format;
    viewInfo.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VKM_CHECK(vkCreateImageView(ctx.device(), &viewInfo, nullptr, &view_));
  } catch (...) {
    reset();
    throw;
  }
}

Image& Image::operator=(Image&& o) noexcept {
  if (this != &o) {
    reset();
    ctx_ = std::exchange(o.ctx_, nullptr);
    image_ = std::exchange(o.image_, VK_NULL_HANDLE);
    memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
    view_ = std::exchange(o.view_, VK_NULL_HANDLE);
    width_ = std::exchange(o.width_, 0);
    height_ = std::exchange(o.height_, 0);
  }
  return *this;
}

void Image::reset() {
  if (!ctx_) return;
  if (view_) vkDestroyImageView(ctx_->device(), view_, nullptr);
  if (image_) vkDestroyImage(ctx_->device(), image_, nullptr);
  if (memory_) vkFreeMemory(ctx_->device(), memory_, nullptr);
  view_ = VK_NULL_HANDLE;
  image_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  ctx_ = nullptr;
}

BufferView::BufferView(const Context& ctx, const Buffer& buffer, VkFormat format, VkDeviceSize offset,
                       VkDeviceSize range, const std::string& name)
    : ctx_(&ctx) {
  VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  info.buffer = buffer.handle();
  info.format = format;
  info.offset = offset;
  info.range = range;
  VKM_CHECK(vkCreateBufferView(ctx.device(), &info, nullptr, &view_));
  ctx.setName(reinterpret_cast<uint64_t>(view_), VK_OBJECT_TYPE_BUFFER_VIEW, name);
}

BufferView& BufferView::operator=(BufferView&& o) noexcept {
  if (this != &o) {
    reset();
    ctx_ = std::exchange(o.ctx_, nullptr);
    view_ = std::exchange(o.view_, VK_NULL_HANDLE);
  }
  return *this;
}

void BufferView::reset() {
  if (!ctx_) return;
  if (view_) vkDestroyBufferView(ctx_->device(), view_, nullptr);
  view_ = VK_NULL_HANDLE;
  ctx_ = nullptr;
}

TimestampPool::TimestampPool(const Context& ctx, uint32_t count) : ctx_(&ctx), count_(count) {
  VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = count;
  VKM_CHECK(vkCreateQueryPool(ctx.device(), &info, nullptr, &pool_));
}

TimestampPool& TimestampPool::operator=(TimestampPool&& o) noexcept {
  if (this != &o) {
    reset();
    ctx_ = std::exchange(o.ctx_, nullptr);
    pool_ = std::exchange(o.pool_, VK_NULL_HANDLE);
    count_ = std::exchange(o.count_, 0);
  }
  return *this;
}

double TimestampPool::elapsedNs(uint32_t first, uint32_t second) const {
  uint64_t values[2] = {};
  uint64_t stamps[2];
  for (int i = 0; i < 2; ++i) {
    VKM_CHECK(vkGetQueryPoolResults(ctx_->device(), pool_, i == 0 ? first : second, 1, sizeof(uint64_t), &values[i],
                                    sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    stamps[i] = values[i];
  }
  return static_cast<double>(stamps[1] - stamps[0]) * ctx_->info().timestampPeriodNs;
}

void TimestampPool::reset() {
  if (ctx_ && pool_) vkDestroyQueryPool(ctx_->device(), pool_, nullptr);
  pool_ = VK_NULL_HANDLE;
  ctx_ = nullptr;
}

}  // namespace vkm
