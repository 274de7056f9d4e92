#pragma once
// Camera-relative coordinates: the scene moved, in double, so that a chosen world point (the
// camera's position) is the origin before anything is narrowed to float. A hit far from the world
// origin but near the camera then keeps float's precision, as every distance the shader computes
// is small. SDF trees keep their own code (it is anchored at each object's bound, sdf.h) and
// follow through SceneDesc::origin.
#include <glm/glm.hpp>

#include <string>

#include "scene/scene_desc.h"

namespace vkm {

// The world point a render places at coordinate 0 for a camera at `camera`: 0 within 64 of the
// world's origin (the scene is packed as it is: the precision suite finds float holding there),
// else the camera's position rounded to a grid 2^-20 of its magnitude (the camera then lies within
// a millionth of its distance from coordinate 0). A function of the camera alone, so a batch
// frame and its single render are packed alike and render alike, and the views of a multi-view
// frame share an origin (near the world's origin; farther out each view renders alone).
glm::dvec3 renderOrigin(glm::dvec3 camera);

// The scene with world point `origin` at coordinate 0: camera, primitives, mesh instances and
// lights moved by -origin; SceneDesc::origin records where the coordinates now start.
SceneDesc cameraRelative(const SceneDesc& scene, glm::dvec3 origin);

// The camera moved into the coordinates of a scene whose origin is `origin`.
CameraDesc cameraRelative(CameraDesc camera, glm::dvec3 origin);

}  // namespace vkm

namespace vkm {

// What float can hold of a scene (the renderer checks it for float builds):
// - error: a size whose square overflows float (the intersection tests square radii), naming the
//   object's JSON path; such a scene renders in double only.
// - warning: the farthest object lies more than 2^23 times the smallest object's size from the
//   camera: the smallest object then spans about one float ulp of its distance, where the
//   precision suite (tests/robustness/REPORT.md) finds float breaking; double holds.
struct FloatRange {
  std::string error, warning;
};
FloatRange checkFloatRange(const SceneDesc& scene);

}  // namespace vkm
