#pragma once
// Edits of a scene's JSON before it is read (the command line's --set, a batch job's "set"), as
// Mitsuba's -D edits its parameters, but of any field. Every edit is applied before validation,
// so a misspelt field is refused as in a file, with its pointer and the nearest valid name.
#include <string>
#include <vector>

#include "scene/json_reader.h"

namespace vkm {

struct SceneOverride {
  std::string pointer;  // RFC 6901, from the document's root: /camera/fov, /objects/2/radius
  Json value;
};
using SceneOverrides = std::vector<SceneOverride>;

// Sets each pointer's value in `root`, in order. The parent of every pointer must exist (an object
// gains the key, an array the index: one of its elements, or its size to append); otherwise an
// Error(Input) names the file, the pointer and the part that is missing.
void applyOverrides(Json& root, const SceneOverrides& overrides, const std::string& file);
// The overrides as text, POINTER=VALUE a line, for identities of cached results ("" when none).
std::string overridesText(const SceneOverrides& overrides);

}  // namespace vkm
