#pragma once
// A scene's image textures on the device: loaded through the image library (io/image_library.h;
// sRGB files decoded to linear), uploaded as half-float RGBA, mip-mapped at load by blits, each
// with its own sampler (filter, wrap). Textures are shared by every material that names the same file with the same sampling.
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "scene/image_textures.h"
#include "scene/scene_desc.h"

namespace vkm {

class Context;
class ComputeProgram;

class TextureSet {
 public:
  TextureSet(const Context& ctx, const SceneDesc& scene);
  ~TextureSet();
  TextureSet(const TextureSet&) = delete;
  TextureSet& operator=(const TextureSet&) = delete;

  uint32_t count() const { return static_cast<uint32_t>(textures_.size()); }
  void bind(const ComputeProgram& program) const;
  size_t deviceBytes() const { return bytes_; }

 private:
  struct Texture {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkSampler sampler = VK_NULL_HANDLE;
  };
  void load(const TextureKey& key, const std::vector<unsigned char>* embedded, const std::string& where,
            const std::string& sceneFile);
  void release();

  const Context& ctx_;
  std::vector<Texture> textures_;
  size_t bytes_ = 0;
};

}  // namespace vkm
