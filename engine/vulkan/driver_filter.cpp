#include "vulkan/driver_filter.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string_view>
#include <system_error>
#include <vector>

namespace vkm {
namespace {

// A manifest's file name: lavapipe's is lvp_icd.json or lvp_icd.ARCH.json, SwiftShader's
// vk_swiftshader_icd.json.
constexpr std::string_view kCpuDriverNames[] = {"lvp", "swiftshader"};

// The folders the loader reads driver manifests from on Linux: XDG config and data folders
// (with their defaults), then /etc, /usr/local/share and /usr/share.
std::vector<std::filesystem::path> manifestFolders() {
  std::vector<std::filesystem::path> roots;
  auto addList = [&roots](const char* list, const char* fallback) {
    std::string_view text = list && *list ? list : fallback;
    for (size_t begin = 0; begin <= text.size();) {
      size_t end = text.find(':', begin);
      if (end == std::string_view::npos) end = text.size();
      if (end > begin) roots.emplace_back(std::string(text.substr(begin, end - begin)));
      begin = end + 1;
    }
  };
  if (const char* home = std::getenv("HOME"); home && *home) {
    const char* configHome = std::getenv("XDG_CONFIG_HOME");
    const char* dataHome = std::getenv("XDG_DATA_HOME");
    roots.emplace_back(configHome && *configHome ? std::filesystem::path(configHome) : std::filesystem::path(home) / ".config");
    roots.emplace_back(dataHome && *dataHome ? std::filesystem::path(dataHome) : std::filesystem::path(home) / ".local/share");
  }
  addList(std::getenv("XDG_CONFIG_DIRS"), "/etc/xdg");
  roots.emplace_back("/etc");
  addList(std::getenv("XDG_DATA_DIRS"), "/usr/local/share:/usr/share");
  std::vector<std::filesystem::path> folders;
  for (const auto& root : roots) folders.push_back(root / "vulkan" / "icd.d");
  return folders;
}

}  // namespace

std::vector<std::filesystem::path> cpuDriverManifests() {
  std::vector<std::filesystem::path> manifests;
  for (const auto& folder : manifestFolders()) {
    std::error_code ec;
    std::vector<std::filesystem::path> here;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
      std::string name = entry.path().filename().string();
      for (std::string_view driver : kCpuDriverNames)
        if (name.find(driver) != std::string::npos && entry.path().extension() == ".json") here.push_back(entry.path());
    }
    std::sort(here.begin(), here.end());  // directory order is the file system's
    // A folder named twice (XDG_DATA_DIRS=/usr/share:/usr/share) must not give two devices.
    for (const auto& manifest : here)
      if (std::find(manifests.begin(), manifests.end(), manifest.lexically_normal()) == manifests.end())
        manifests.push_back(manifest.lexically_normal());
  }
  return manifests;
}

bool openOnlyCpuDrivers() {
  for (const char* chosen : {"VK_LOADER_DRIVERS_SELECT", "VK_DRIVER_FILES", "VK_ICD_FILENAMES", "VK_ADD_DRIVER_FILES"})
    if (const char* value = std::getenv(chosen); value && *value) return false;
  std::string files;
  for (const auto& manifest : cpuDriverManifests()) files += (files.empty() ? "" : ":") + manifest.string();
  if (files.empty()) return false;
  setenv("VK_DRIVER_FILES", files.c_str(), 1);
  return true;
}

}  // namespace vkm
