#pragma once
// Which Vulkan drivers the loader opens. vkCreateInstance loads every installed driver (Debian's
// Mesa brings six: Intel twice, AMD, virtio, gfxstream, lavapipe), even where the device will be
// lavapipe because the machine has no GPU: `vkmarch devices` 0.10 s against 0.075 s with lavapipe
// alone, a warm render's first dispatch about 10 ms later (spheres.json, median 75.1 -> 65.3 ms).
// Where the caller knows the device will be a CPU one, the loader is handed the CPU drivers'
// manifests alone
// (VK_DRIVER_FILES, loader 1.3.207 and later; older loaders ignore it and open all). Not
// VK_LOADER_DRIVERS_SELECT: with it the loader reports every driver it skips as a warning, which
// the validation messenger counts.
#include <filesystem>
#include <string>
#include <vector>

namespace vkm {

// The manifests of the CPU drivers known here (lavapipe, SwiftShader) in the loader's search
// folders, in its order, each once; empty when none is installed.
std::vector<std::filesystem::path> cpuDriverManifests();

// Restricts the loader to the CPU drivers: sets VK_DRIVER_FILES to their manifests, unless the
// user chose drivers already (VK_LOADER_DRIVERS_SELECT, VK_DRIVER_FILES, VK_ICD_FILENAMES or
// VK_ADD_DRIVER_FILES is set) or no CPU driver's manifest is found (then every driver is opened,
// as without this). Call before any Vulkan instance is made, on a thread that alone touches the
// environment. Returns whether it restricted.
bool openOnlyCpuDrivers();

}  // namespace vkm
