#include "scene/model_scene.h"

#include <filesystem>

namespace vkm {

Json modelSceneJson(const std::string& modelPath) {
  std::error_code ec;
  std::filesystem::path absolute = std::filesystem::absolute(modelPath, ec);
  return Json{
      {"image", {{"width", 1280}, {"height", 720}, {"samples", 4}}},
      {"background", {0.32, 0.34, 0.38}},
      {"ambient", {0.9, 0.9, 1.0}},
      {"camera", {{"position", {1.1, 0.8, 2.0}}, {"look_at", {0, 0, 0}}, {"fov", 35}}},
      {"objects", Json::array({{{"type", "mesh"}, {"file", ec ? modelPath : absolute.string()}}})},
      {"lights",
       Json::array({{{"type", "directional"}, {"direction", {0.45, -0.8, -0.55}}, {"intensity", 0.85}},
                    {{"type", "directional"}, {"direction", {-0.8, -0.2, -0.3}}, {"intensity", 0.3}, {"shadows", false}}})},
  };
}

}  // namespace vkm
