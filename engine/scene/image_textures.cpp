#include "scene/image_textures.h"

#include <algorithm>

namespace vkm {

std::vector<TextureKey> imageTextures(const SceneDesc& scene) {
  std::vector<TextureKey> keys;
  for (const MaterialDesc& m : scene.materials) {
    if (m.texture.kind != TextureKind::Image) continue;
    TextureKey key{m.texture.file, m.texture.filter, m.texture.clamp};
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  return keys;
}

uint32_t imageTextureIndex(const SceneDesc& scene, const TextureDesc& texture) {
  std::vector<TextureKey> keys = imageTextures(scene);
  auto it = std::find(keys.begin(), keys.end(), TextureKey{texture.file, texture.filter, texture.clamp});
  return it == keys.end() ? 0 : static_cast<uint32_t>(it - keys.begin());
}

}  // namespace vkm
