#pragma once
// Cameras and lights a model file holds (glTF cameras and KHR_lights_punctual lights; Collada,
// FBX and the other formats Assimp reads), in the file's world space, mapped onto vkmarch's:
// - a glTF camera looks down its node's -Z with +Y up; its yfov becomes `fov` (the image's own
//   aspect is kept, not the file's aspectRatio); other formats' cameras use Assimp's position,
//   look-at and up vectors and horizontal half-angle; orthographic cameras are skipped with a
//   warning (vkmarch's camera is a pinhole);
// - point and spot lights keep their position and colour x intensity (glTF: candela, as vkmarch
//   intensity one to one) and their attenuation, glTF's inverse square becoming [1e-4, 0, 1] (a0
//   keeps it finite at the light); a spot's cone half-angle is the outer cone angle, its cos^a
//   falloff reaching one half midway between the inner and outer angles (a = 0 for equal ones);
//   directional lights (glTF: lux) their direction and colour x intensity. Other kinds (ambient,
//   area) are skipped with a warning.
#include <string>
#include <vector>

#include "desc/camera_desc.h"
#include "desc/light_desc.h"

namespace vkm {

struct ModelCamera {
  std::string name;  // its node's
  CameraDesc camera;
};

struct ModelLight {
  std::string name;
  LightDesc light;
};

struct ModelExtras {
  std::vector<ModelCamera> cameras;
  std::vector<ModelLight> lights;
};

// Throws Error(Input) naming the file when Assimp cannot read it. Each version of a file is read
// once per process.
ModelExtras readModelExtras(const std::string& path);

}  // namespace vkm
