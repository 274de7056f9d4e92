#pragma once
// The build step after describeScene (scene_loader.h): what a scene needs besides its own text.
#include "scene/scene_desc.h"

namespace vkm {

// Reads the model files a camera or a light list names ("from"); loads every described mesh (files and generators, several at once) and appends each file's
// materials to the scene's as FILE#NAME; lowers each SDF object's step scale to what its
// deformations and displacements need; adds a material and a primitive for every light with a
// shape. Once: a built scene is left as it is. Throws Error(Input) naming the file and the JSON
// pointer of the object that names a model or mesh that cannot be read.
void buildScene(SceneDesc& scene);

}  // namespace vkm
