#include "scene/scene_overrides.h"

#include <cstdlib>

#include "core/error.h"
#include "core/text.h"

namespace vkm {

SceneOverrides parseOverrides(const std::vector<std::string>& arguments) {
  SceneOverrides out;
  for (const std::string& arg : arguments) {
    size_t eq = arg.find('=');
    auto refuse = [&](const std::string& reason) {
      fail(ErrorKind::Input, "--set '" + printable(arg) + "': " + reason);
    };
    if (eq == std::string::npos) refuse("expected /json/pointer=value");
    SceneOverride o;
    o.pointer = arg.substr(0, eq);
    if (o.pointer.empty() || o.pointer[0] != '/') refuse("the pointer must start with '/' (as /camera/fov)");
    try {
      (void)Json::json_pointer(o.pointer);
    } catch (const Json::exception&) {
      refuse("not a JSON pointer ('~' must be written ~0 or ~1)");
    }
    std::string text = arg.substr(eq + 1);
    if (text.empty()) refuse("no value after '='");
    // JSON where it parses (numbers must be finite: 1e999 is refused, not read as text), else text.
    try {
      o.value = Json::parse(text);
    } catch (const Json::parse_error&) {
      o.value = text;
    } catch (const Json::out_of_range&) {
      refuse("number out of range (numbers must be finite)");
    }
    out.push_back(std::move(o));
  }
  return out;
}

void applyOverrides(Json& root, const SceneOverrides& overrides, const std::string& file) {
  for (const SceneOverride& o : overrides) {
    Json::json_pointer pointer(o.pointer);
    Json::json_pointer parent = pointer.parent_pointer();
    std::string key = pointer.back();
    auto refuse = [&](const std::string& reason) {
      failAt(file, o.pointer, "--set: " + reason);
    };
    if (!root.contains(parent)) refuse(parent.to_string() + " is not in the scene");
    Json& node = root[parent];
    if (node.is_object()) {
      node[key] = o.value;
    } else if (node.is_array()) {
      char* end = nullptr;
      unsigned long long index = key == "-" ? node.size() : std::strtoull(key.c_str(), &end, 10);
      bool digits = key == "-" || (!key.empty() && end && *end == '\0' && (key == "0" || key[0] != '0'));
      if (!digits) refuse("'" + printable(key) + "' is not an index of the array " + parent.to_string());
      if (index > node.size())
        refuse("index " + key + " is past the end of " + parent.to_string() + " (" + std::to_string(node.size()) +
               " elements; " + std::to_string(node.size()) + " or '-' appends)");
      if (index == node.size())
        node.push_back(o.value);
      else
        node[size_t(index)] = o.value;
    } else {
      refuse(parent.to_string() + " is " + jsonTypeName(node) + ", not an object or array");
    }
  }
}

std::string overridesText(const SceneOverrides& overrides) {
  std::string text;
  for (const SceneOverride& o : overrides) text += "--set " + o.pointer + "=" + o.value.dump() + "\n";
  return text;
}

}  // namespace vkm
