#pragma once
// Where a scene's things are, and a camera that sees all of them: for `render --frame`, models
// rendered without a scene, and the preview's F key.
#include <glm/glm.hpp>

#include "scene/scene_desc.h"

namespace vkm {

struct SceneBounds {
  glm::dvec3 lo{0}, hi{0};  // an axis-aligned box around every bounded thing
  glm::dvec3 center{0};
  double radius = 1;        // of a sphere holding the box
  bool empty = true;        // nothing bounded (only planes, unbounded SDF shapes): centre and
                            // radius then come from the camera
};

// Analytic primitives (planes excepted: unbounded), SDF objects (their bounding spheres) and mesh
// instances (their boxes under their transforms); lights are left out.
SceneBounds sceneBounds(const SceneDesc& scene);

// The camera moved along its view direction to look at the bounds' centre from the nearest point
// where the whole box fits both fields of view (aspect: width / height), `margin` widening them
// (1.1: a tenth to spare). Up and field of view are kept.
CameraDesc framedCamera(const CameraDesc& camera, const SceneBounds& bounds, double aspect, double margin = 1.1);

}  // namespace vkm
