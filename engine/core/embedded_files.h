#pragma once
// Files compiled into the binary by cmake/embed_files.cmake (shaders, the default scene).
#include <optional>
#include <span>
#include <string_view>

namespace vkm {

struct EmbeddedFile {
  std::string_view path;  // relative to the embedded folder, '/'-separated
  std::string_view data;
};

inline std::optional<std::string_view> findEmbedded(std::span<const EmbeddedFile> files, std::string_view path) {
  for (const EmbeddedFile& f : files)
    if (f.path == path) return f.data;
  return std::nullopt;
}

}  // namespace vkm

namespace vkm::shaders { std::span<const vkm::EmbeddedFile> embeddedFiles(); }
namespace vkm::builtin_scenes { std::span<const vkm::EmbeddedFile> embeddedFiles(); }
