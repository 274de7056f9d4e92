#include "scene/json_reader.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/text.h"

namespace vkm {

void failAt(const std::string& file, const std::string& pointer, const std::string& reason) {
  fail(ErrorKind::Input, file + ": " + (pointer.empty() ? "/" : pointer) + ": " + reason);
}

std::string jsonTypeName(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "a number";
    case Json::value_t::string: return "a string";
    case Json::value_t::array: return "an array";
    case Json::value_t::object: return "an object";
    default: return "an unsupported value";
  }
}

Json parseJson(const std::string& text, const std::string& file) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line L, column C: ..."
    std::string what = e.what();
    auto at = what.find("parse error");
    fail(ErrorKind::Input, file + ": malformed JSON: " + (at == std::string::npos ? what : what.substr(at)));
  } catch (const Json::out_of_range& e) {
    // e.g. "number overflow parsing '1e999'": JSON numbers must be finite doubles.
    std::string what = e.what();
    auto at = what.find("] ");
    fail(ErrorKind::Input, file + ": malformed JSON: " + (at == std::string::npos ? what : what.substr(at + 2)) +
                               " (numbers must be finite)");
  }
}

Json readJsonFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(ErrorKind::Input, path + ": is a directory, not a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ErrorKind::Input, path + ": cannot read file: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail(ErrorKind::Input, path + ": cannot read file: " + std::strerror(errno));
  return parseJson(text.str(), path);
}

JsonObject::JsonObject(const Json& node, std::string pointer, const std::string& file,
                       std::initializer_list<std::string_view> allowed)
    : node_(node), pointer_(std::move(pointer)), file_(file) {
  if (!node_.is_object()) failAt(file_, pointer_, "expected an object, got " + jsonTypeName(node_));
  std::vector<std::string_view> names(allowed);
  for (const auto& [key, value] : node_.items()) {
    bool known = false;
    for (std::string_view a : names) known = known || a == key;
    if (known) continue;
    std::string hint = didYouMean(key, names), list;
    for (std::string_view a : names) list += (list.empty() ? "" : ", ") + std::string(a);
    fail(key, "unknown field" + (hint.empty() ? " (expected one of: " + list + ")" : hint));
  }
}

const Json* JsonObject::find(std::string_view key) const {
  auto it = node_.find(key);
  return it == node_.end() ? nullptr : &*it;
}

const Json& JsonObject::raw(std::string_view key) const {
  const Json* j = find(key);
  if (!j) fail(key, "required field is missing");
  return *j;
}

void JsonObject::fail(std::string_view key, const std::string& reason) const { failAt(file_, pointer(key), reason); }
void JsonObject::failHere(const std::string& reason) const { failAt(file_, pointer_, reason); }

double JsonObject::number(std::string_view key, std::optional<double> fallback) const {
  const Json* j = find(key);
  if (!j) {
    if (!fallback) fail(key, "required field is missing");
    return *fallback;
  }
  if (!j->is_number()) fail(key, "expected a number, got " + jsonTypeName(*j));
  double v = j->get<double>();
  if (!std::isfinite(v)) fail(key, "must be finite");
  if (std::abs(v) > kMaxSceneMagnitude) fail(key, "beyond the float range (magnitude at most 3.4e38), got " + formatNumber(v));
  return v;
}

double JsonObject::positive(std::string_view key, std::optional<double> fallback) const {
  double v = number(key, fallback);
  if (!(v > 0)) fail(key, "must be greater than 0, got " + formatNumber(v));
  return v;
}

double JsonObject::nonNegative(std::string_view key, std::optional<double> fallback) const {
  double v = number(key, fallback);
  if (v < 0) fail(key, "must not be negative, got " + formatNumber(v));
  return v;
}

uint32_t JsonObject::integer(std::string_view key, uint32_t min, uint32_t max, std::optional<uint32_t> fallback) const {
  const Json* j = find(key);
  if (!j) {
    if (!fallback) fail(key, "required field is missing");
    return *fallback;
  }
  if (!j->is_number()) fail(key, "expected an integer, got " + jsonTypeName(*j));
  double v = j->get<double>();
  if (!std::isfinite(v) || v != std::floor(v)) fail(key, "expected an integer, got " + formatNumber(v));
  if (v < min || v > max)
    fail(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + formatNumber(v));
  return static_cast<uint32_t>(v);
}

bool JsonObject::boolean(std::string_view key, std::optional<bool> fallback) const {
  const Json* j = find(key);
  if (!j) {
    if (!fallback) fail(key, "required field is missing");
    return *fallback;
  }
  if (!j->is_boolean()) fail(key, "expected true or false, got " + jsonTypeName(*j));
  return j->get<bool>();
}

std::string JsonObject::string(std::string_view key, std::optional<std::string> fallback) const {
  const Json* j = find(key);
  if (!j) {
    if (!fallback) fail(key, "required field is missing");
    return *fallback;
  }
  if (!j->is_string()) fail(key, "expected a string, got " + jsonTypeName(*j));
  return j->get<std::string>();
}

glm::dvec3 JsonObject::vec3(std::string_view key, std::optional<glm::dvec3> fallback) const {
  const Json* j = find(key);
  if (!j) {
    if (!fallback) fail(key, "required field is missing");
    return *fallback;
  }
  if (!j->is_array() || j->size() != 3) fail(key, "expected an array of 3 numbers, got " + jsonTypeName(*j));
  glm::dvec3 v;
  for (int i = 0; i < 3; ++i) {
    const Json& e = (*j)[static_cast<size_t>(i)];
    if (!e.is_number()) failAt(file_, pointer(key) + "/" + std::to_string(i), "expected a number, got " + jsonTypeName(e));
    v[i] = e.get<double>();
    if (!std::isfinite(v[i])) failAt(file_, pointer(key) + "/" + std::to_string(i), "must be finite");
    if (std::abs(v[i]) > kMaxSceneMagnitude)
      failAt(file_, pointer(key) + "/" + std::to_string(i),
             "beyond the float range (magnitude at most 3.4e38), got " + formatNumber(v[i]));
  }
  return v;
}

glm::dvec2 JsonObject::pair(std::string_view key, const std::string& shape) const {
  const Json& j = raw(key);
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) fail(key, "expected " + shape);
  glm::dvec2 v(j[0].get<double>(), j[1].get<double>());
  if (!std::isfinite(v.x) || !std::isfinite(v.y)) fail(key, "expected " + shape + " of finite numbers");
  return v;
}

glm::dvec3 JsonObject::direction(std::string_view key, std::optional<glm::dvec3> fallback) const {
  glm::dvec3 v = vec3(key, fallback);
  double len = glm::length(v);
  if (!(len > 0) || !std::isfinite(len)) fail(key, "a direction must have non-zero length");
  return v / len;
}

glm::dvec3 JsonObject::rgb(std::string_view key, std::optional<glm::dvec3> fallback) const {
  const Json* j = find(key);
  glm::dvec3 v;
  if (j && j->is_number()) {
    v = glm::dvec3(number(key));
  } else {
    if (j && !j->is_array()) fail(key, "expected a number or an array of 3 numbers (RGB), got " + jsonTypeName(*j));
    v = vec3(key, fallback);
  }
  for (int i = 0; i < 3; ++i)
    if (v[i] < 0) fail(key, "colour and intensity components must not be negative, got " + formatNumber(v[i]));
  return v;
}

JsonObject JsonObject::object(std::string_view key, std::initializer_list<std::string_view> allowed) const {
  return JsonObject(raw(key), pointer(key), file_, allowed);
}

}  // namespace vkm
