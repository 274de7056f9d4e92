#include "cli/device_option.h"

#include <charconv>

namespace vkm::cli {

std::optional<DeviceChoice> parseDeviceChoice(const std::string& text) {
  if (text == "auto") return DeviceChoice{};
  if (text == "cpu") return DeviceChoice{DeviceChoice::Kind::Cpu, 0};
  uint32_t index = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), index);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return DeviceChoice{DeviceChoice::Kind::Index, index};
}

CLI::Option* addDeviceOption(CLI::App& app, DeviceChoice& device, const std::string& help) {
  CLI::Validator valid(
      [](std::string& text) -> std::string {
        return parseDeviceChoice(text) ? "" : "expected auto, cpu or a device index, got '" + text + "'";
      },
      "auto|cpu|N");
  return app
      .add_option_function<std::string>(
          "--device", [&device](const std::string& text) { device = *parseDeviceChoice(text); }, help)
      ->check(valid)
      ->default_str("auto");
}

}  // namespace vkm::cli
