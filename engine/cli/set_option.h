#pragma once
// `--set /json/pointer=value`, the command line's scene edits: the POINTER=VALUE syntax parsed
// into SceneOverrides (scene/scene_overrides.h applies them). The value is JSON (a number, an
// array, true, "text"); text that is not JSON is taken as a string, so
// `--set /objects/0/material=glass` needs no quotes.
#include <string>
#include <vector>

#include "scene/scene_overrides.h"

namespace vkm {

// Parses "POINTER=VALUE" arguments; a malformed one is an Error(Input) naming it and --set.
SceneOverrides overridesFromCommandLine(const std::vector<std::string>& arguments);
// The edits as --set arguments, one a line (image metadata).
std::string overridesAsArguments(const SceneOverrides& overrides);

}  // namespace vkm
