// Writes a scene's meshes, every instance in world space, as one binary PLY (through Assimp's
// exporter), so a peer renderer (tests/bench/mitsuba_compare.py) traces the same triangles.
//   export_mesh SCENE OUT.ply
#include <glm/gtc/matrix_inverse.hpp>

#include <cstdio>
#include <exception>

#include "mesh/triangle_mesh.h"
#include "scene/scene_loader.h"
#include "support/mesh_files.h"

int main(int argc, char** argv) {
  using namespace vkm;
  if (argc != 3) {
    std::fprintf(stderr, "usage: export_mesh SCENE OUT.ply\n");
    return 1;
  }
  try {
    SceneDesc scene = loadScene(argv[1]);
    TriangleMesh out;
    out.source = argv[1];
    out.materials.push_back(MaterialDesc{});
    for (const MeshInstanceDesc& inst : scene.meshInstances) {
      const TriangleMesh& mesh = *scene.meshes[inst.mesh].mesh;
      const auto base = static_cast<uint32_t>(out.positions.size());
      glm::dmat3 normalMatrix = glm::inverseTranspose(glm::dmat3(inst.worldFromObject));
      for (size_t v = 0; v < mesh.positions.size(); ++v) {
        out.positions.push_back(glm::vec3(inst.worldFromObject * glm::dvec4(glm::dvec3(mesh.positions[v]), 1.0)));
        if (!mesh.normals.empty()) out.normals.push_back(glm::vec3(glm::normalize(normalMatrix * glm::dvec3(mesh.normals[v]))));
      }
      for (const glm::uvec3& t : mesh.triangles) out.triangles.push_back(t + base);
    }
    if (out.normals.size() != out.positions.size()) out.normals.clear();  // some mesh without normals: none
    out.triangleMaterial.assign(out.triangles.size(), 0);
    test::writeMeshFile(out, argv[2], "plyb");
    std::printf("%s: %zu triangles, %zu vertices\n", argv[2], out.triangles.size(), out.positions.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "export_mesh: %s\n", e.what());
    return 1;
  }
  return 0;
}
