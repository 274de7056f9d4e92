#include "render/texture_set.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

// Imath's float to half (round to nearest even; F16C where the build targets it), inline in its
// header: no table, no library to link.
#define IMATH_HALF_NO_LOOKUP_TABLE
#include <Imath/half.h>

#include "core/error.h"
#include "io/image_reader.h"
#include "shared/constants.h"
#include "vulkan/check.h"
#include "vulkan/compute_program.h"
#include "vulkan/context.h"
#include "vulkan/resources.h"

namespace vkm {
namespace {

constexpr VkFormat kFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

// Linear RGBA float pixels of an image file; sRGB-encoded files (PNG, JPEG) are decoded.
FloatImage loadLinearRgba(const std::string& file, const std::vector<unsigned char>* embedded, const std::string& where,
                          const std::string& sceneFile) {
  FloatImage linear;
  try {
    linear = readLinearImage(file, embedded);
  } catch (const Error& e) {
    fail(ErrorKind::Input, sceneFile + ": " + where + "/file: " + e.what());
  }
  // Always four channels: grey becomes RGB, a missing alpha becomes 1.
  const int n = linear.channels;
  const int order[4] = {0, n >= 3 ? 1 : 0, n >= 3 ? 2 : 0, n == 4 ? 3 : (n == 2 ? 1 : -1)};
  FloatImage rgba(linear.width, linear.height, 4);
  // Texels go to the device as half floats: a value past the half range (65504) would become
  // infinity there and a black pixel; it is clamped to it, and a texel that is not a number, or
  // negative, is refused.
  std::array<size_t, 4> notFinite{};
  std::array<float, 4> lowest;
  lowest.fill(std::numeric_limits<float>::max());
  for (size_t p = 0; p < linear.pixels(); ++p)
    for (size_t c = 0; c < 4; ++c) {
      float v = order[c] < 0 ? 1.0f : linear.values[p * size_t(n) + size_t(order[c])];
      if (!std::isfinite(v)) ++notFinite[c];
      else lowest[c] = std::min(lowest[c], v);
      rgba.values[p * 4 + c] = std::clamp(v, 0.0f, 65504.0f);
    }
  for (size_t c = 0; c < 4; ++c)
    if (notFinite[c] > 0 || lowest[c] < 0)
      fail(ErrorKind::Input, sceneFile + ": " + where + "/file: " + file + ": texels must be finite and not negative (" +
                                 std::to_string(notFinite[c]) + " not finite in channel " + std::to_string(c) +
                                 ", minimum " + std::to_string(lowest[c]) + ")");
  return rgba;
}

void imageBarrier(VkCommandBuffer cmd, VkImage image, uint32_t level, uint32_t levels, VkImageLayout from,
                  VkImageLayout to, VkAccessFlags srcAccess, VkAccessFlags dstAccess, VkPipelineStageFlags srcStage,
                  VkPipelineStageFlags dstStage) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = srcAccess;
  b.dstAccessMask = dstAccess;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, level, levels, 0, 1};
  vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

// Records the copy of level 0 from `staging` and each further level blitted from the one above,
// leaving every level ready for the compute shader.
void recordUploadAndMips(VkCommandBuffer cmd, VkBuffer staging, VkImage image, uint32_t width, uint32_t height,
                         uint32_t levels) {
  imageBarrier(cmd, image, 0, levels, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
               VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
  VkBufferImageCopy copy{};
  copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.imageExtent = {width, height, 1};
  vkCmdCopyBufferToImage(cmd, staging, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
  int32_t w = static_cast<int32_t>(width), h = static_cast<int32_t>(height);
  for (uint32_t level = 1; level < levels; ++level) {
    imageBarrier(cmd, image, level - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                 VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                 VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level - 1, 0, 1};
    blit.srcOffsets[1] = {w, h, 1};
    w = std::max(1, w / 2);
    h = std::max(1, h / 2);
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
    blit.dstOffsets[1] = {w, h, 1};
    vkCmdBlitImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                   &blit, VK_FILTER_LINEAR);
  }
  if (levels > 1)
    imageBarrier(cmd, image, 0, levels - 1, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_TRANSFER_READ_BIT, VK_ACCESS_SHADER_READ_BIT,
                 VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
  imageBarrier(cmd, image, levels - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT,
               VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
}

// The sampler a texture key asks for: its filter, wrapping and mip levels.
VkSamplerCreateInfo samplerInfoFor(const TextureKey& key, uint32_t levels) {
  VkFilter filter = key.filter == TextureFilter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
  VkSamplerAddressMode address = key.clamp ? VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE : VK_SAMPLER_ADDRESS_MODE_REPEAT;
  VkSamplerCreateInfo samplerInfo{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  samplerInfo.magFilter = filter;
  samplerInfo.minFilter = filter;
  samplerInfo.mipmapMode =
      key.filter == TextureFilter::Trilinear ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST;
  samplerInfo.addressModeU = samplerInfo.addressModeV = samplerInfo.addressModeW = address;
  samplerInfo.maxLod = float(levels);
  return samplerInfo;
}

}  // namespace

TextureSet::TextureSet(const Context& ctx, const SceneDesc& scene) : ctx_(ctx) {
  try {
    for (const TextureKey& key : imageTextures(scene)) {
      const TextureDesc* texture = nullptr;
      for (const MaterialDesc& m : scene.materials)
        if (!texture && m.texture.kind == TextureKind::Image && m.texture.file == key.file) texture = &m.texture;
      load(key, texture->embedded.get(), texture->where, scene.file);
    }
  } catch (...) {
    release();
    throw;
  }
}

TextureSet::~TextureSet() { release(); }

void TextureSet::release() {
  VkDevice device = ctx_.device();
  for (Texture& t : textures_) {
    if (t.sampler) vkDestroySampler(device, t.sampler, nullptr);
    if (t.view) vkDestroyImageView(device, t.view, nullptr);
    if (t.image) vkDestroyImage(device, t.image, nullptr);
    if (t.memory) vkFreeMemory(device, t.memory, nullptr);
  }
  textures_.clear();
}

void TextureSet::load(const TextureKey& key, const std::vector<unsigned char>* embedded, const std::string& where,
                      const std::string& sceneFile) {
  FloatImage rgba = loadLinearRgba(key.file, embedded, where, sceneFile);
  const uint32_t width = static_cast<uint32_t>(rgba.width), height = static_cast<uint32_t>(rgba.height);
  const DeviceInfo& info = ctx_.info();
  if (width > info.maxImageDimension2D || height > info.maxImageDimension2D)
    fail(ErrorKind::Device, sceneFile + ": " + where + "/file: image " + std::to_string(width) + "x" +
                                std::to_string(height) + " exceeds the device's limit of " +
                                std::to_string(info.maxImageDimension2D));
  VkFormatProperties formatProps;
  vkGetPhysicalDeviceFormatProperties(ctx_.physicalDevice(), kFormat, &formatProps);
  VkFormatFeatureFlags need = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
                              VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT;
  if ((formatProps.optimalTilingFeatures & need) != need)
    fail(ErrorKind::Device, info.name + " cannot filter and blit R16G16B16A16_SFLOAT images (needed for textures)");
  const uint32_t levels = 1 + static_cast<uint32_t>(std::floor(std::log2(std::max(width, height))));

  // Half-float texels into a staging buffer.
  size_t bytes = size_t(width) * height * 4 * sizeof(uint16_t);
  Buffer staging(ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload, "texture staging");
  auto* halves = static_cast<uint16_t*>(staging.mapped());
  for (size_t i = 0; i < rgba.values.size(); ++i) halves[i] = imath_float_to_half(rgba.values[i]);
  staging.flush();

  textures_.emplace_back();
  Texture& t = textures_.back();
  VkImageCreateInfo imageInfo{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  imageInfo.imageType = VK_IMAGE_TYPE_2D;
  imageInfo.format = kFormat;
  imageInfo.extent = {width, height, 1};
  imageInfo.mipLevels = levels;
  imageInfo.arrayLayers = 1;
  imageInfo.samples = VK_SAMPLE_COUNT_1_BIT;
  imageInfo.tiling = VK_IMAGE_TILING_OPTIMAL;
  imageInfo.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  VKM_CHECK(vkCreateImage(ctx_.device(), &imageInfo, nullptr, &t.image));
  ctx_.setName(reinterpret_cast<uint64_t>(t.image), VK_OBJECT_TYPE_IMAGE, "texture " + key.file);
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(ctx_.device(), t.image, &req);
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = ctx_.findMemoryType(req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  VKM_CHECK(vkAllocateMemory(ctx_.device(), &alloc, nullptr, &t.memory));
  VKM_CHECK(vkBindImageMemory(ctx_.device(), t.image, t.memory, 0));
  bytes_ += req.size;

  // Level 0 from the staging buffer, then each level blitted from the one above.
  ctx_.submitAndWait([&](VkCommandBuffer cmd) { recordUploadAndMips(cmd, staging.handle(), t.image, width, height, levels); });

  VkImageViewCreateInfo viewInfo{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  viewInfo.image = t.image;
  viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
  viewInfo.format = kFormat;
  viewInfo.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levels, 0, 1};
  VKM_CHECK(vkCreateImageView(ctx_.device(), &viewInfo, nullptr, &t.view));

  VkSamplerCreateInfo samplerInfo = samplerInfoFor(key, levels);
  VKM_CHECK(vkCreateSampler(ctx_.device(), &samplerInfo, nullptr, &t.sampler));
}

void TextureSet::bind(const ComputeProgram& program) const {
  std::vector<VkDescriptorImageInfo> images;
  for (const Texture& t : textures_) images.push_back({t.sampler, t.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
  program.bindSampledImages(VKM_BINDING_TEXTURES, images);
}

}  // namespace vkm
