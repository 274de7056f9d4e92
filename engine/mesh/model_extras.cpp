#include "mesh/model_extras.h"

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>

#include "core/error.h"
#include "core/warning.h"
#include "core/text.h"

namespace vkm {
namespace {

glm::dmat4 toGlm(const aiMatrix4x4& m) {
  // Assimp's matrices are row-major (a1..a4 the first row); glm's constructor takes columns.
  return glm::dmat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4);
}

// The world transform of the node named `name` (identity when there is none).
glm::dmat4 nodeToWorld(const aiScene& scene, const aiString& name) {
  const aiNode* node = scene.mRootNode ? scene.mRootNode->FindNode(name) : nullptr;
  glm::dmat4 m(1.0);
  for (; node; node = node->mParent) m = toGlm(node->mTransformation) * m;
  return m;
}

glm::dvec3 point(const glm::dmat4& m, const aiVector3D& p) { return glm::dvec3(m * glm::dvec4(p.x, p.y, p.z, 1.0)); }
glm::dvec3 vector(const glm::dmat4& m, const aiVector3D& v) { return glm::dvec3(m * glm::dvec4(v.x, v.y, v.z, 0.0)); }

// Camera i of the scene as vkmarch's pinhole camera, or nothing (orthographic or degenerate: warned).
std::optional<ModelCamera> modelCamera(const aiScene& scene, unsigned i, const std::string& path, bool gltf) {
  const aiCamera& c = *scene.mCameras[i];
  glm::dmat4 m = nodeToWorld(scene, c.mName);
  CameraDesc d;
  if (gltf) {
    // The node's frame is the camera's (Assimp 5.2 also copies the node's translation into
    // mPosition, which the node transform already holds), and mHorizontalFOV is yfov x aspect.
    d.position = point(m, aiVector3D(0, 0, 0));
    d.lookAt = d.position + glm::normalize(vector(m, aiVector3D(0, 0, -1)));
    d.up = glm::normalize(vector(m, aiVector3D(0, 1, 0)));
    d.fovY = glm::degrees(double(c.mHorizontalFOV) / (c.mAspect > 0 ? double(c.mAspect) : 1.0));
  } else {
    d.position = point(m, c.mPosition);
    d.lookAt = d.position + glm::normalize(vector(m, c.mLookAt));
    d.up = glm::normalize(vector(m, c.mUp));
    double aspect = c.mAspect > 0 ? double(c.mAspect) : 16.0 / 9.0;
    d.fovY = glm::degrees(2.0 * std::atan(std::tan(double(c.mHorizontalFOV)) / aspect));
  }
  if (!(d.fovY > 0 && d.fovY < 180) || !std::isfinite(d.position.x + d.position.y + d.position.z + d.lookAt.x +
                                                       d.lookAt.y + d.lookAt.z + d.up.x + d.up.y + d.up.z)) {
    // Orthographic cameras (no field of view) and degenerate ones: vkmarch's camera is a pinhole.
    warn(printable(path) + ": camera '" + printable(c.mName.C_Str()) +
         "' is orthographic or has no usable position, direction or field of view: skipped");
    return std::nullopt;
  }
  return ModelCamera{c.mName.C_Str(), d};
}

// Light i of the scene as a point, spot or directional light, or nothing (another kind: warned).
std::optional<ModelLight> modelLight(const aiScene& scene, unsigned i, const std::string& path) {
  const aiLight& l = *scene.mLights[i];
  glm::dmat4 m = nodeToWorld(scene, l.mName);
  LightDesc d;
  d.intensity = {l.mColorDiffuse.r, l.mColorDiffuse.g, l.mColorDiffuse.b};
  glm::dvec3 a(l.mAttenuationConstant, l.mAttenuationLinear, l.mAttenuationQuadratic);
  if (!(a.x > 0)) a.x = 1e-4;  // inverse square, finite at the light
  if (a.y < 0 || a.z < 0 || !std::isfinite(a.x + a.y + a.z)) a = {1, 0, 0};
  d.attenuation = a;
  glm::dvec3 direction = vector(m, l.mDirection);
  switch (l.mType) {
    case aiLightSource_POINT:
      d.kind = LightKind::Point;
      d.position = point(m, l.mPosition);
      break;
    case aiLightSource_SPOT: {
      d.kind = LightKind::Spot;
      d.position = point(m, l.mPosition);
      d.direction = glm::normalize(direction);
      double outer = std::clamp(double(l.mAngleOuterCone), 1e-6, glm::half_pi<double>());
      double inner = std::clamp(double(l.mAngleInnerCone), 0.0, outer);
      d.coneAngle = glm::degrees(outer);
      d.coneExponent = inner < outer ? std::log(0.5) / std::log(std::cos(0.5 * (inner + outer))) : 0.0;
      break;
    }
    case aiLightSource_DIRECTIONAL:
      d.kind = LightKind::Directional;
      d.direction = glm::normalize(direction);
      break;
    default:
      warn(printable(path) + ": light '" + printable(l.mName.C_Str()) +
           "' is of a kind vkmarch has no match for (only point, spot and directional): skipped");
      return std::nullopt;
  }
  bool finite = std::isfinite(d.position.x + d.position.y + d.position.z + d.direction.x + d.direction.y + d.direction.z +
                              d.intensity.x + d.intensity.y + d.intensity.z);
  if (!finite || d.intensity.x < 0 || d.intensity.y < 0 || d.intensity.z < 0)
    fail(ErrorKind::Input, path + ": light '" + printable(l.mName.C_Str()) + "' has no usable position, direction or colour");
  return ModelLight{l.mName.C_Str(), d};
}

}  // namespace

ModelExtras readModelExtras(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(ErrorKind::Input, path + ": no such model file");
  // A scene may name one file for its camera, its lights and (a lone model) its scene: Assimp
  // reads it once per version of the file (path, size and modification time).
  static std::mutex mutex;
  static std::map<std::string, ModelExtras> read;
  auto mtime = std::filesystem::last_write_time(path, ec).time_since_epoch().count();
  std::string key = path + "\n" + std::to_string(std::filesystem::file_size(path, ec)) + "\n" + std::to_string(mtime);
  {
    std::lock_guard lock(mutex);
    if (auto it = read.find(key); it != read.end()) return it->second;
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene || !scene->mRootNode) fail(ErrorKind::Input, path + ": cannot read the model: " + importer.GetErrorString());
  std::string ext = lowerExtension(path);
  const bool gltf = ext == ".gltf" || ext == ".glb";

  ModelExtras extras;
  for (unsigned i = 0; i < scene->mNumCameras; ++i)
    if (auto c = modelCamera(*scene, i, path, gltf)) extras.cameras.push_back(*c);
  for (unsigned i = 0; i < scene->mNumLights; ++i)
    if (auto l = modelLight(*scene, i, path)) extras.lights.push_back(*l);
  std::lock_guard lock(mutex);
  read.emplace(key, extras);
  return extras;
}

}  // namespace vkm
