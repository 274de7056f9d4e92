#include "scene/scene_build.h"

#include <filesystem>
#include <future>

#include "core/error.h"
#include "mesh/mesh_generator.h"
#include "mesh/mesh_loader.h"
#include "mesh/model_extras.h"
#include "scene/camera_fields.h"
#include "scene/light_shapes.h"
#include "scene/sdf.h"

namespace vkm {
namespace {

TriangleMesh loadSource(const MeshSource& from, const std::string& sceneFile) {
  switch (from.kind) {
    case MeshSource::Kind::Icosphere: return icosphere(from.subdivisions, from.radius);
    case MeshSource::Kind::TorusKnot: return torusKnot(from.triangles, from.p, from.q, from.radius, from.tube);
    case MeshSource::Kind::File: break;
  }
  try {
    return loadMesh(from.path, sceneFile + ": " + from.where + "/file");
  } catch (const Error& e) {
    failAt(sceneFile, from.where + "/file", e.what());
  }
}

// The meshes, read in parallel (each file's parse and checks are independent), then joined to the
// scene in order, so material indices do not depend on which load finished first.
void loadMeshes(SceneDesc& scene) {
  std::vector<std::future<TriangleMesh>> loads;
  // Each load gets its own copy of what it reads: the loop below writes to the scene meanwhile.
  for (const MeshDesc& m : scene.meshes)
    loads.push_back(std::async(scene.meshes.size() > 1 ? std::launch::async : std::launch::deferred,
                               [from = m.from, file = scene.file] { return loadSource(from, file); }));
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    MeshDesc& mesh = scene.meshes[i];
    auto loaded = std::make_shared<TriangleMesh>(loads[i].get());
    mesh.source = loaded->source;
    for (const MaterialDesc& m : loaded->materials) {
      mesh.materials.push_back(static_cast<uint32_t>(scene.materials.size()));
      scene.materials.push_back(m);
      scene.materials.back().name = std::filesystem::path(mesh.source).filename().string() + "#" + m.name;
      // A texture the file names is reported at the object that loads the file (POINTER/file).
      if (m.texture.kind == TextureKind::Image) scene.materials.back().texture.where = mesh.from.where;
    }
    mesh.mesh = std::move(loaded);
  }
}

// The model files references name, and failures at the reference.
class ModelFiles {
 public:
  explicit ModelFiles(const std::string& sceneFile) : sceneFile_(sceneFile) {}

  // The reference's file (relative to the scene's folder) and name ("" for none). A file whose own
  // name holds '#' is taken whole.
  std::pair<std::string, std::string> resolve(const ModelReference& r) const {
    auto path = [&](const std::string& f) {
      std::filesystem::path p(f);
      if (p.is_relative()) p = std::filesystem::path(sceneFile_).parent_path() / p;
      return p.lexically_normal().string();
    };
    std::error_code ec;
    size_t hash = r.text.rfind('#');
    if (hash == std::string::npos || std::filesystem::is_regular_file(path(r.text), ec)) return {path(r.text), ""};
    return {path(r.text.substr(0, hash)), r.text.substr(hash + 1)};
  }

  // Its cameras and lights (read once per process however many references name it).
  ModelExtras extras(const ModelReference& r, const std::string& file) const {
    try {
      return readModelExtras(file);
    } catch (const Error& e) {
      fail(r, e.what());
    }
  }

  // The name's entry of a model's cameras or lights, or a "did you mean" failure.
  template <typename Entry>
  const Entry& named(const ModelReference& r, const std::vector<Entry>& entries, const std::string& name,
                     const std::string& file, const char* what) const {
    std::vector<std::string_view> names;
    for (const Entry& e : entries) {
      if (e.name == name) return e;
      names.push_back(e.name);
    }
    std::string list;
    for (const Entry& e : entries) list += (list.empty() ? "" : ", ") + e.name;
    fail(r, file + " has no " + what + " named '" + name + "'" + didYouMean(name, names) +
                " (it has: " + (list.empty() ? std::string("none") : list) + ")");
  }

  [[noreturn]] void fail(const ModelReference& r, const std::string& reason) const {
    failAt(sceneFile_, r.where + "/from", reason);
  }

 private:
  const std::string& sceneFile_;
};

// The model cameras and lights the scene names, in their places; the scene's camera fields over
// the model's camera.
void readModelReferences(SceneDesc& scene) {
  ModelFiles files(scene.file);
  if (scene.cameraFromModel) {
    const CameraFromModel& c = *scene.cameraFromModel;
    auto [file, name] = files.resolve(c.from);
    ModelExtras extras = files.extras(c.from, file);
    if (extras.cameras.empty()) files.fail(c.from, file + " holds no camera");
    CameraDesc base =
        name.empty() ? extras.cameras.front().camera : files.named(c.from, extras.cameras, name, file, "camera").camera;
    scene.camera = applyCameraEdit(base, c.edit, scene.file, c.from.where);
    scene.cameraFromModel.reset();
  }
  // Read in the file's order (the first bad entry is the one reported), inserted last first (an
  // insertion leaves the places of those before it as they were).
  std::vector<std::vector<LightDesc>> read;
  for (const LightsFromModel& l : scene.lightsFromModels) {
    auto [file, name] = files.resolve(l.from);
    ModelExtras extras = files.extras(l.from, file);
    if (extras.lights.empty()) files.fail(l.from, file + " holds no light vkmarch can use (point, spot or directional)");
    std::vector<ModelLight> chosen = extras.lights;
    if (!name.empty()) chosen = {files.named(l.from, extras.lights, name, file, "light")};
    std::vector<LightDesc>& lights = read.emplace_back();
    for (ModelLight& m : chosen) {
      m.light.where = l.from.where;
      m.light.intensity *= l.intensityScale;
      m.light.castsShadows = l.castsShadows;
      lights.push_back(m.light);
    }
  }
  for (size_t i = read.size(); i-- > 0;) {
    auto at = scene.lights.begin() + static_cast<std::ptrdiff_t>(scene.lightsFromModels[i].at);
    scene.lights.insert(at, read[i].begin(), read[i].end());
  }
  scene.lightsFromModels.clear();
}

}  // namespace

void buildScene(SceneDesc& scene) {
  if (scene.built) return;
  readModelReferences(scene);
  loadMeshes(scene);
  for (SdfObjectDesc& d : scene.sdfObjects) d.stepScale = sdfStepScale(d, scene.file);
  addLightShapes(scene);
  scene.built = true;
}

}  // namespace vkm
