// Mesh files through the scene loader: OBJ (+MTL), PLY binary and ASCII, glTF and GLB, written by
// Assimp's exporter from a generated mesh and read back; materials onto the classic model;
// instancing; errors that name the file and the JSON field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"
#include "mesh/mesh_generator.h"
#include "mesh/triangle_mesh.h"
#include "scene/scene_loader.h"
#include "support/mesh_files.h"

namespace vkm {
namespace {

class MeshLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("vkmarch_mesh_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  SceneDesc sceneWith(const std::string& objects) {
    std::string file = path("scene.json");
    std::ofstream(file) << R"({"objects": [)" << objects << "]}";
    return loadScene(file);
  }
  std::filesystem::path dir_;
};

TEST_F(MeshLoaderTest, EveryFormatLoadsTheSameMesh) {
  TriangleMesh knot = torusKnot(2000);
  knot.materials[0].name = "paint";
  struct Format {
    const char* file;
    const char* id;
    bool normals;
  };
  for (Format f : {Format{"knot.obj", "obj", true}, Format{"knot.ply", "ply", true}, Format{"knot_binary.ply", "plyb", true},
                   Format{"knot.gltf", "gltf2", true}, Format{"knot.glb", "glb2", true}}) {
    test::writeMeshFile(knot, path(f.file), f.id);
    SceneDesc scene = sceneWith(std::string(R"({"type": "mesh", "file": ")") + f.file + "\"}");
    ASSERT_EQ(scene.meshes.size(), 1u) << f.file;
    const TriangleMesh& got = *scene.meshes[0].mesh;
    EXPECT_EQ(got.triangles.size(), knot.triangles.size()) << f.file;
    EXPECT_EQ(got.normals.empty(), !f.normals) << f.file;
    // The same geometry: equal bounds and equal total area.
    auto area = [](const TriangleMesh& m) {
      double a = 0;
      for (const glm::uvec3& t : m.triangles)
        a += 0.5 * glm::length(glm::cross(glm::dvec3(m.positions[t.y] - m.positions[t.x]),
                                          glm::dvec3(m.positions[t.z] - m.positions[t.x])));
      return a;
    };
    EXPECT_NEAR(area(got), area(knot), 1e-4 * area(knot)) << f.file;
    glm::vec3 lo(1e30f), hi(-1e30f), klo(1e30f), khi(-1e30f);
    for (glm::vec3 p : got.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    for (glm::vec3 p : knot.positions) klo = glm::min(klo, p), khi = glm::max(khi, p);
    EXPECT_LT(glm::length(lo - klo) + glm::length(hi - khi), 1e-4f) << f.file;
    // Smooth normals survive: each vertex normal near the generator's at the same position.
    if (!got.normals.empty()) {
      // The generator's normal at each position (quantized to 1e-4; the knot's vertices are
      // farther apart), looked up for every loaded vertex.
      auto key = [](glm::vec3 p) {
        glm::ivec3 q = glm::ivec3(glm::round(p * 1e4f));
        return std::to_string(q.x) + "," + std::to_string(q.y) + "," + std::to_string(q.z);
      };
      std::map<std::string, glm::vec3> expected;
      for (size_t v = 0; v < knot.positions.size(); ++v) expected[key(knot.positions[v])] = knot.normals[v];
      size_t matched = 0, agree = 0;
      for (size_t v = 0; v < got.positions.size(); ++v) {
        auto it = expected.find(key(got.positions[v]));
        if (it == expected.end()) continue;
        ++matched;
        agree += glm::dot(glm::normalize(got.normals[v]), glm::normalize(it->second)) > 0.999f;
      }
      EXPECT_GT(matched, got.positions.size() * 99 / 100) << f.file;
      EXPECT_EQ(agree, matched) << f.file;
    }
  }
}

TEST_F(MeshLoaderTest, ObjMaterialsMapOntoTheClassicModel) {
  std::ofstream(path("tri.obj")) << "mtllib tri.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl glass\nf 1 2 3\n";
  std::ofstream(path("tri.mtl")) << "newmtl glass\nKa 0.1 0.1 0.1\nKd 0.5 0.25 0.2\nKs 0.8 0.8 0.8\nNs 120\nd 0.25\nNi 1.33\n";
  SceneDesc scene = sceneWith(R"({"type": "mesh", "file": "tri.obj"})");
  ASSERT_EQ(scene.meshes.size(), 1u);
  const TriangleMesh& mesh = *scene.meshes[0].mesh;
  EXPECT_TRUE(mesh.normals.empty()) << "no vn lines: flat shading";
  const MaterialDesc& m = scene.materials.at(scene.meshes[0].materials.at(mesh.triangleMaterial[0]));
  EXPECT_EQ(m.name, "tri.obj#glass");
  EXPECT_NEAR(m.color.x, 0.5, 1e-6);
  EXPECT_NEAR(m.color.y, 0.25, 1e-6);
  EXPECT_NEAR(m.kd, 1.0, 1e-12);
  EXPECT_NEAR(m.ka, 0.2, 1e-6);  // Ka relative to Kd
  EXPECT_NEAR(m.ks, 1.0, 1e-12);
  EXPECT_NEAR(m.specularColor.x, 0.8, 1e-6);
  EXPECT_NEAR(m.shininess, 120, 1e-9);
  EXPECT_NEAR(m.kt, 0.75, 1e-6);
  EXPECT_NEAR(m.ior, 1.33, 1e-6);
}

TEST_F(MeshLoaderTest, InstancesShareOneMeshAndOverrideMaterials) {
  test::writeMeshFile(icosphere(2), path("ball.ply"), "plyb");
  std::ofstream(path("scene.json")) << R"({"materials": {"red": {"color": [1, 0, 0]}}, "objects": [
      {"type": "mesh", "file": "ball.ply"},
      {"type": "mesh", "file": "ball.ply", "material": "red", "transform": {"translate": [3, 0, 0]}},
      {"type": "mesh", "generator": {"type": "icosphere", "subdivisions": 1}}]})";
  SceneDesc scene = loadScene(path("scene.json"));
  EXPECT_EQ(scene.meshes.size(), 2u);
  ASSERT_EQ(scene.meshInstances.size(), 3u);
  EXPECT_EQ(scene.meshInstances[0].mesh, scene.meshInstances[1].mesh);
  EXPECT_FALSE(scene.meshInstances[0].material.has_value());
  EXPECT_EQ(scene.materials.at(*scene.meshInstances[1].material).name, "red");
  EXPECT_EQ(scene.meshInstances[1].worldFromObject[3][0], 3.0);
  EXPECT_EQ(scene.meshes[1].mesh->triangles.size(), 80u);
}

// describeScene reads no mesh file; buildScene loads several at once and still joins their
// materials in the scene's order, whichever load ends first; a file that cannot be read names the
// object that names it, however many others load beside it.
TEST_F(MeshLoaderTest, TheDescriptionReadsNoMeshAndTheBuildKeepsTheScenesOrder) {
  std::ofstream(path("a.obj")) << "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl first\nf 1 2 3\n";
  std::ofstream(path("a.mtl")) << "newmtl first\nKd 1 0 0\n";
  std::ofstream(path("b.obj")) << "mtllib b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl second\nf 1 2 3\n";
  std::ofstream(path("b.mtl")) << "newmtl second\nKd 0 1 0\n";
  test::writeMeshFile(icosphere(4), path("big.ply"), "plyb");  // the slowest load, named first
  Json json = parseJson(R"({"objects": [{"type": "mesh", "file": "big.ply"}, {"type": "mesh", "file": "a.obj"},
                                        {"type": "mesh", "file": "b.obj"}]})", path("scene.json"));
  SceneDesc described = describeScene(json, path("scene.json"));
  ASSERT_EQ(described.meshes.size(), 3u);
  for (const MeshDesc& m : described.meshes) EXPECT_EQ(m.mesh, nullptr) << m.from.path;
  EXPECT_EQ(described.meshes[1].from.path, path("a.obj"));
  size_t jsonMaterials = described.materials.size();
  SceneDesc built = described;
  buildScene(built);
  // Each file's materials in a block of their own, the blocks in the order of the objects.
  size_t next = jsonMaterials;
  for (const MeshDesc& m : built.meshes)
    for (uint32_t index : m.materials) EXPECT_EQ(index, next++) << m.source;
  EXPECT_EQ(built.materials.size(), next);
  auto named = [&](const MeshDesc& m, const std::string& name) {
    for (uint32_t index : m.materials)
      if (built.materials[index].name == name) return true;
    return false;
  };
  EXPECT_TRUE(named(built.meshes[1], "a.obj#first"));
  EXPECT_TRUE(named(built.meshes[2], "b.obj#second"));
  EXPECT_EQ(built.meshes[0].mesh->triangles.size(), 5120u);
  buildScene(built);  // once: a second build adds nothing
  EXPECT_EQ(built.materials.size(), next);

  std::ofstream(path("broken.ply")) << "ply\nformat nonsense\n";
  Json bad = parseJson(R"({"objects": [{"type": "mesh", "file": "big.ply"}, {"type": "mesh", "file": "a.obj"},
                                       {"type": "mesh", "file": "broken.ply"}]})", path("scene.json"));
  SceneDesc broken = describeScene(bad, path("scene.json"));
  try {
    buildScene(broken);
    FAIL() << "built a scene with an unreadable mesh";
  } catch (const Error& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("/objects/2/file"), std::string::npos) << what;
    EXPECT_NE(what.find("broken.ply"), std::string::npos) << what;
  }
}

TEST_F(MeshLoaderTest, BadMeshesNameTheFileAndTheField) {
  auto message = [&](const std::string& objects) {
    try {
      sceneWith(objects);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  std::string missing = message(R"({"type": "mesh", "file": "nowhere.obj"})");
  EXPECT_NE(missing.find("/objects/0/file"), std::string::npos) << missing;
  EXPECT_NE(missing.find("nowhere.obj"), std::string::npos) << missing;
  std::ofstream(path("junk.ply")) << "ply\nformat nonsense\n";
  std::string junk = message(R"({"type": "mesh", "file": "junk.ply"})");
  EXPECT_NE(junk.find("/objects/0/file"), std::string::npos) << junk;
  // A PLY under another name is checked as a PLY (Assimp goes by the content too): the fuzzer's
  // binary PLY named .gltf with a corrupt property line crashed Assimp's PLY reader.
  std::ofstream(path("ply.gltf"), std::ios::binary)
      << std::string("ply\nformat binary_little_endian 1.0\nelement vertex 642\nproperty f\x02\x00\x03\n", 66);
  std::string disguised = message(R"({"type": "mesh", "file": "ply.gltf"})");
  EXPECT_NE(disguised.find("/objects/0/file"), std::string::npos) << disguised;
  EXPECT_NE(disguised.find("PLY"), std::string::npos) << disguised;
  std::string both = message(R"({"type": "mesh", "file": "a.obj", "generator": {"type": "icosphere"}})");
  EXPECT_NE(both.find("exactly one"), std::string::npos) << both;
  std::string generator = message(R"({"type": "mesh", "generator": {"type": "teapot"}})");
  EXPECT_NE(generator.find("/objects/0/generator/type"), std::string::npos) << generator;
  std::string typo = message(R"({"type": "mesh", "fiel": "a.obj"})");
  EXPECT_NE(typo.find("did you mean 'file'"), std::string::npos) << typo;
}

}  // namespace
}  // namespace vkm
