#include "cli/set_option.h"

#include "core/error.h"
#include "core/text.h"

namespace vkm {

SceneOverrides overridesFromCommandLine(const std::vector<std::string>& arguments) {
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

std::string overridesAsArguments(const SceneOverrides& overrides) {
  std::string text;
  for (const SceneOverride& o : overrides) text += (text.empty() ? "" : "\n") + ("--set " + o.pointer + "=" + o.value.dump());
  return text;
}

}  // namespace vkm
