#include "scene/scene_overrides.h"

#include <cstdlib>

#include "core/error.h"
#include "core/text.h"

namespace vkm {

void applyOverrides(Json& root, const SceneOverrides& overrides, const std::string& file) {
  for (const SceneOverride& o : overrides) {
    Json::json_pointer pointer(o.pointer);
    Json::json_pointer parent = pointer.parent_pointer();
    std::string key = pointer.back();
    auto refuse = [&](const std::string& reason) {
      failAt(file, o.pointer, "scene edit: " + reason);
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
  for (const SceneOverride& o : overrides) text += o.pointer + "=" + o.value.dump() + "\n";
  return text;
}

}  // namespace vkm
