#pragma once
// Typed, located access to one JSON object of a scene or job file. Every failure throws an
// Error(Input) that reads "FILE: /json/pointer: reason". Unknown keys are rejected with the
// nearest valid name as a suggestion.
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/text.h"  // formatNumber, used with every field message

namespace vkm {

using Json = nlohmann::json;

// Parses text as JSON; a syntax error names the file, line and column.
Json parseJson(const std::string& text, const std::string& file);
// Reads and parses a file; unreadable files are reported with the OS reason.
Json readJsonFile(const std::string& path);

class JsonObject {
 public:
  // Checks that `node` is an object whose keys are all in `allowed`.
  JsonObject(const Json& node, std::string pointer, const std::string& file,
             std::initializer_list<std::string_view> allowed);

  bool has(std::string_view key) const { return node_.contains(key); }
  const Json& raw(std::string_view key) const;  // required
  std::string pointer(std::string_view key) const { return pointer_ + "/" + std::string(key); }
  const std::string& pointer() const { return pointer_; }
  const std::string& file() const { return file_; }

  double number(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  double positive(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  double nonNegative(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  uint32_t integer(std::string_view key, uint32_t min, uint32_t max, std::optional<uint32_t> fallback = std::nullopt) const;
  bool boolean(std::string_view key, std::optional<bool> fallback = std::nullopt) const;
  std::string string(std::string_view key, std::optional<std::string> fallback = std::nullopt) const;
  glm::dvec3 vec3(std::string_view key, std::optional<glm::dvec3> fallback = std::nullopt) const;
  // Two finite numbers; anything else fails with "expected " + `shape` (e.g. "[width, height]").
  glm::dvec2 pair(std::string_view key, const std::string& shape) const;
  glm::dvec3 direction(std::string_view key, std::optional<glm::dvec3> fallback = std::nullopt) const;  // unit
  // An RGB triple of non-negative numbers; a single number means grey.
  glm::dvec3 rgb(std::string_view key, std::optional<glm::dvec3> fallback = std::nullopt) const;
  // An object child.
  JsonObject object(std::string_view key, std::initializer_list<std::string_view> allowed) const;

  [[noreturn]] void fail(std::string_view key, const std::string& reason) const;
  [[noreturn]] void failHere(const std::string& reason) const;

 private:
  const Json* find(std::string_view key) const;
  const Json& node_;
  std::string pointer_;
  const std::string& file_;
};

// Error helper for values outside an object context (array elements, whole documents).
[[noreturn]] void failAt(const std::string& file, const std::string& pointer, const std::string& reason);
std::string jsonTypeName(const Json& j);

// Scene numbers reach the shader as float in float builds: a magnitude beyond the float range
// is refused where it is read (not rendered as infinity), and a transform's scale, whose inverse
// the shader uses too, must lie in [kMinScale, kMaxScale].
inline constexpr double kMaxSceneMagnitude = 3.4028234663852886e38;  // FLT_MAX
inline constexpr double kMinScale = 1e-30, kMaxScale = 1e30;

}  // namespace vkm
