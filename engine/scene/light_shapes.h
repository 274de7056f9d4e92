#pragma once
// What a camera or a mirror sees of a light: its shape (LightDesc::shape), a primitive of the
// scene that emits the light's intensity. A sphere at a point or spot light, a disk facing a spot
// light's axis, or a Warn light's emitter rectangle (a thin box, glowing on the side the light
// faces unless two-sided). The light's own shadow rays pass its shape; the other lights' see an
// ordinary occluder, unless the shape casts no shadows.
#include "scene/scene_desc.h"

namespace vkm {

// Adds a material and a primitive for every light that has a shape (the loader, once).
void addLightShapes(SceneDesc& scene);

// Places every shape from its light again, and sets its emission to the light's intensity (after
// a light moved or changed: animation keys).
void placeLightShapes(SceneDesc& scene);

}  // namespace vkm
