#pragma once
// --device auto|cpu|N, parsed into the engine's typed DeviceChoice: the only place the words are read.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "vulkan/context.h"

namespace vkm::cli {

// "auto", "cpu" or a device index; nullopt for anything else.
std::optional<DeviceChoice> parseDeviceChoice(const std::string& text);

// Adds --device to `app`, writing `device`; a bad value is a parse error naming the option.
CLI::Option* addDeviceOption(CLI::App& app, DeviceChoice& device, const std::string& help);

}  // namespace vkm::cli
