#include "scene/scene_build.h"

#include <filesystem>
#include <future>

#include "core/error.h"
#include "mesh/mesh_generator.h"
#include "mesh/mesh_loader.h"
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

}  // namespace

void buildScene(SceneDesc& scene) {
  if (scene.built) return;
  loadMeshes(scene);
  for (SdfObjectDesc& d : scene.sdfObjects) d.stepScale = sdfStepScale(d, scene.file);
  addLightShapes(scene);
  scene.built = true;
}

}  // namespace vkm
