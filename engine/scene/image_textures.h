#pragma once
// A scene's distinct image textures, in order of first use: a material's texture index is its
// position in that list (gpu_scene.cpp packs it, render/texture_set.cpp uploads them in it).
#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene_desc.h"

namespace vkm {

struct TextureKey {
  std::string file;
  TextureFilter filter;
  bool clamp;
  bool operator==(const TextureKey&) const = default;
};

std::vector<TextureKey> imageTextures(const SceneDesc& scene);
uint32_t imageTextureIndex(const SceneDesc& scene, const TextureDesc& texture);

}  // namespace vkm
