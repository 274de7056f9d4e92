#include "mesh/mesh_loader.h"

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/warning.h"
#include "core/text.h"
#include "mesh/mesh_file_checks.h"

namespace vkm {
namespace {

glm::dvec3 rgb(const aiColor3D& c) { return {c.r, c.g, c.b}; }
double maxComponent(glm::dvec3 v) { return std::max({v.x, v.y, v.z}); }

// What the loader is reading and where warnings go: "SCENE: /objects/N/file" when a scene loads
// the file, else the file itself.
struct LoadContext {
  const aiScene& scene;
  std::string path;
  std::filesystem::path folder;
  std::string where;
  void warn(const std::string& what) const { vkm::warn(printable(where.empty() ? path : where) + ": " + printable(what)); }
};

bool sameLetters(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// A texture path as files written elsewhere spell it: Windows separators (.\wal67ar.jpg), another
// letter case than the file on disk (Textures/WOOD.JPG), or a folder that is not there with the file
// beside the model. Returns "" when no such file exists.
std::string findTexture(const std::filesystem::path& folder, std::string name) {
  std::replace(name.begin(), name.end(), '\\', '/');
  std::error_code ec;
  std::filesystem::path given(name);
  std::filesystem::path direct = given.is_absolute() ? given : folder / given;
  if (std::filesystem::is_regular_file(direct, ec)) return direct.lexically_normal().string();
  // Component by component, letters in any case.
  std::filesystem::path at = given.is_absolute() ? given.root_path() : folder;
  bool found = true;
  for (const std::filesystem::path& part : given.relative_path().lexically_normal()) {
    std::string p = part.string();
    if (p == "." || p.empty()) continue;
    if (p == "..") {
      at = at / "..";
      continue;
    }
    bool matched = false;
    for (const auto& entry : std::filesystem::directory_iterator(at.empty() ? "." : at, ec))
      if (sameLetters(entry.path().filename().string(), p)) {
        at = entry.path();
        matched = true;
        break;
      }
    if (!matched) {
      found = false;
      break;
    }
  }
  if (found && std::filesystem::is_regular_file(at, ec)) return at.lexically_normal().string();
  // The bare name beside the model.
  std::string leaf = given.filename().string();
  for (const auto& entry : std::filesystem::directory_iterator(folder.empty() ? "." : folder, ec))
    if (entry.is_regular_file(ec) && sameLetters(entry.path().filename().string(), leaf))
      return entry.path().lexically_normal().string();
  return "";
}

// The file's diffuse (or base colour) texture as an image texture: a file resolved against the
// model's folder, or an image the model holds (a .glb's). One that cannot be found is a warning and
// the material keeps its base colour.
void mapTexture(const aiMaterial& m, aiTextureType type, const LoadContext& ctx, MaterialDesc& d) {
  aiString path;
  if (m.GetTexture(type, 0, &path) != AI_SUCCESS || path.length == 0) return;
  std::string file = path.C_Str();
  if (const aiTexture* embedded = ctx.scene.GetEmbeddedTexture(file.c_str())) {
    if (embedded->mHeight != 0 || embedded->mWidth == 0) {
      ctx.warn("material '" + d.name + "': its texture " + file + " is stored as raw texels, which vkmarch does not read: the base colour is used");
      return;
    }
    std::string hint = embedded->achFormatHint;
    if (hint.empty() || hint.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789") != std::string::npos) hint = "png";
    const auto* bytes = reinterpret_cast<const unsigned char*>(embedded->pcData);
    d.texture.kind = TextureKind::Image;
    d.texture.target = TextureTarget::Diffuse;
    d.texture.embedded = std::make_shared<const std::vector<unsigned char>>(bytes, bytes + embedded->mWidth);
    d.texture.file = ctx.path + "#texture" + file.substr(file.starts_with("*") ? 1 : 0) + "." + (hint == "jpeg" ? "jpg" : hint);
    return;
  }
  std::string resolved = findTexture(ctx.folder, file);
  if (resolved.empty()) {
    ctx.warn("material '" + d.name + "': texture '" + file + "' not found (looked in " +
             (ctx.folder.empty() ? std::string(".") : ctx.folder.string()) + "): the base colour is used");
    return;
  }
  d.texture.kind = TextureKind::Image;
  d.texture.target = TextureTarget::Diffuse;
  d.texture.file = resolved;
}

// A material value read from a model file: finite, and within [lo, hi].
void checkMaterialValue(const std::string& path, const MaterialDesc& d, const char* key, double v, double lo, double hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return;
  std::ostringstream s;
  s << path << ": material '" << d.name << "': " << key << " must be a number in [" << lo << ", " << hi << "], got " << v;
  fail(ErrorKind::Input, s.str());
}
void checkMaterialColor(const std::string& path, const MaterialDesc& d, const char* key, glm::dvec3 c) {
  for (int i = 0; i < 3; ++i) checkMaterialValue(path, d, key, c[i], 0, 1e6);
}

// OBJ/MTL and other Phong-style files: Kd -> C (k_d 1), Ka -> k_a (relative to Kd), Ks -> S (k_s 1),
// Ns -> n, d -> k_t = 1 - d, Ni -> ior, map_Kd -> an image texture.
MaterialDesc classicMaterial(const aiMaterial& m, const LoadContext& ctx) {
  const std::string& path = ctx.path;
  MaterialDesc d;
  aiString name;
  if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) d.name = name.C_Str();
  // Formats without materials (PLY, STL) get Assimp's unnamed stand-in, white with Ka = Ks = 1,
  // which would glow: such meshes take vkmarch's default material instead.
  std::string ext = lowerExtension(path);
  if ((ext == ".ply" || ext == ".stl") && d.name.empty()) return d;
  aiColor3D kd(0.8f, 0.8f, 0.8f), ka(0, 0, 0), ks(0, 0, 0);
  m.Get(AI_MATKEY_COLOR_DIFFUSE, kd);
  m.Get(AI_MATKEY_COLOR_AMBIENT, ka);
  m.Get(AI_MATKEY_COLOR_SPECULAR, ks);
  checkMaterialColor(path, d, "Kd (diffuse colour)", rgb(kd));
  checkMaterialColor(path, d, "Ka (ambient colour)", rgb(ka));
  checkMaterialColor(path, d, "Ks (specular colour)", rgb(ks));
  d.color = rgb(kd);
  d.kd = 1;
  double diffuse = maxComponent(d.color);
  d.ka = diffuse > 0 ? std::min(1.0, maxComponent(rgb(ka)) / diffuse) : 0;
  if (d.ka == 0) d.ka = 0.1;  // files without Ka still get some ambient
  d.specularColor = rgb(ks);
  d.ks = maxComponent(d.specularColor) > 0 ? 1 : 0;
  float shininess = 0, opacity = 1, ior = 1.5f;
  if (m.Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS) {
    checkMaterialValue(path, d, "Ns (shininess)", double(shininess), 0, 1e30);
    if (shininess > 0) d.shininess = double(shininess);
  }
  if (m.Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS) {
    checkMaterialValue(path, d, "d (opacity)", double(opacity), 0, 1);
    d.kt = 1.0 - double(opacity);
  }
  if (m.Get(AI_MATKEY_REFRACTI, ior) == AI_SUCCESS) {
    checkMaterialValue(path, d, "Ni (index of refraction)", double(ior), 0, 100);
    if (ior > 0) d.ior = double(ior);
  }
  mapTexture(m, aiTextureType_DIFFUSE, ctx, d);
  return d;
}

// glTF's metallic-roughness onto the classic model: C = base (1 - metallic), k_d 1, k_a 0.1;
// Schlick's W with F0 = mix(0.04, base, metallic) and k_s 1; the Blinn exponent equivalent to the
// roughness (alpha = roughness^2, n = 2 / alpha^2 - 2); k_t = 1 - alpha for blended materials.
MaterialDesc gltfMaterial(const aiMaterial& m, const LoadContext& ctx) {
  const std::string& path = ctx.path;
  MaterialDesc d = classicMaterial(m, ctx);
  aiColor4D base(1, 1, 1, 1);
  if (m.Get(AI_MATKEY_BASE_COLOR, base) != AI_SUCCESS) m.Get(AI_MATKEY_COLOR_DIFFUSE, base);
  float metallic = 1, roughness = 1;
  m.Get(AI_MATKEY_METALLIC_FACTOR, metallic);
  m.Get(AI_MATKEY_ROUGHNESS_FACTOR, roughness);
  for (int i = 0; i < 4; ++i) checkMaterialValue(path, d, "baseColorFactor", double(base[i]), 0, 1e6);
  checkMaterialValue(path, d, "metallicFactor", double(metallic), 0, 1);
  checkMaterialValue(path, d, "roughnessFactor", double(roughness), 0, 1);
  glm::dvec3 baseColor(base.r, base.g, base.b);
  d.color = baseColor * (1.0 - double(metallic));
  d.kd = 1;
  d.ka = 0.1;
  d.fresnel = FresnelMode::Schlick;
  d.f0 = glm::mix(glm::dvec3(0.04), baseColor, double(metallic));
  d.specularColor = glm::dvec3(1);
  d.ks = 1;
  d.specularModel = SpecularModel::Blinn;
  double alpha = std::max(1e-3, double(roughness) * double(roughness));
  d.shininess = std::min(1e6, 2.0 / (alpha * alpha) - 2.0);
  aiString mode;
  d.kt = m.Get("$mat.gltf.alphaMode", 0, 0, mode) == AI_SUCCESS && std::string(mode.C_Str()) == "BLEND"
             ? std::clamp(1.0 - double(base.a), 0.0, 1.0)
             : 0.0;
  d.texture = {};
  mapTexture(m, aiTextureType_BASE_COLOR, ctx, d);
  if (d.texture.kind == TextureKind::None) mapTexture(m, aiTextureType_DIFFUSE, ctx, d);
  return d;
}

}  // namespace

bool isMeshFile(const std::string& path) {
  std::string ext = lowerExtension(path);
  if (ext.empty() || ext == ".json") return false;
  return Assimp::Importer().IsExtensionSupported(ext);
}

namespace {

// Assimp's scene of `path`: read and validated first, post-processed only after the faces are
// checked: Assimp's loaders can leave a mesh's primitive types at odds with its faces (a fuzzed
// binary PLY), and its triangulation aborts the process on that (an assertion in Debian's build).
const aiScene& readScene(Assimp::Importer& importer, const std::string& path) {
  std::string patched = checkMeshFile(path);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = patched.empty() ? importer.ReadFile(path, aiProcess_ValidateDataStructure)
                                         : importer.ReadFileFromMemory(patched.data(), patched.size(),
                                                                       aiProcess_ValidateDataStructure, "ply");
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode)
    fail(ErrorKind::Input, path + ": cannot read the mesh: " + importer.GetErrorString());
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    aiMesh& am = *scene->mMeshes[m];
    unsigned types = 0;
    for (unsigned f = 0; f < am.mNumFaces; ++f) {
      unsigned n = am.mFaces[f].mNumIndices;
      if (n == 0) fail(ErrorKind::Input, path + ": face " + std::to_string(f) + " of mesh " + std::to_string(m) + " has no vertex");
      types |= n == 1 ? aiPrimitiveType_POINT : n == 2 ? aiPrimitiveType_LINE : n == 3 ? aiPrimitiveType_TRIANGLE : aiPrimitiveType_POLYGON;
    }
    am.mPrimitiveTypes = types;
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) fail(ErrorKind::Input, path + ": cannot read the mesh: " + importer.GetErrorString());
  return *scene;
}

// Every triangle mesh of the (pre-transformed) scene into one vertex and triangle list; normals
// and uvs for all vertices where any mesh has them.
void gatherTriangles(const aiScene& scene, const std::string& path, TriangleMesh& mesh) {
  bool anyNormals = false, anyUvs = false;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    anyNormals = anyNormals || scene.mMeshes[m]->HasNormals();
    anyUvs = anyUvs || scene.mMeshes[m]->HasTextureCoords(0);
  }
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& am = *scene.mMeshes[m];
    if (!(am.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    uint32_t base = static_cast<uint32_t>(mesh.positions.size());
    for (unsigned v = 0; v < am.mNumVertices; ++v) {
      mesh.positions.emplace_back(am.mVertices[v].x, am.mVertices[v].y, am.mVertices[v].z);
      if (anyNormals)
        mesh.normals.push_back(am.HasNormals() ? glm::vec3(am.mNormals[v].x, am.mNormals[v].y, am.mNormals[v].z)
                                               : glm::vec3(0));
      if (anyUvs)
        mesh.uvs.push_back(am.HasTextureCoords(0) ? glm::vec2(am.mTextureCoords[0][v].x, am.mTextureCoords[0][v].y)
                                                  : glm::vec2(0));
    }
    uint32_t material = std::min<uint32_t>(am.mMaterialIndex, static_cast<uint32_t>(mesh.materials.size() - 1));
    for (unsigned f = 0; f < am.mNumFaces; ++f) {
      const aiFace& face = am.mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= am.mNumVertices)
          fail(ErrorKind::Input, path + ": face " + std::to_string(f) + " of mesh " + std::to_string(m) + " uses vertex " +
                                     std::to_string(face.mIndices[k]) + " of " + std::to_string(am.mNumVertices));
      mesh.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
      mesh.triangleMaterial.push_back(material);
    }
  }
}

// Non-finite positions are refused; non-finite normals and texture coordinates are dropped, not
// silently rendered: a normal becomes 0 (its triangles are shaded flat, mesh_packing.cpp), a uv
// (0, 0); the file is named once.
void repairAttributes(const std::string& path, TriangleMesh& mesh) {
  for (const glm::vec3& p : mesh.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      fail(ErrorKind::Input, path + ": a vertex position is NaN or infinite");
  size_t badNormals = 0, badUvs = 0;
  for (glm::vec3& n : mesh.normals)
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) {
      n = glm::vec3(0);
      ++badNormals;
    }
  for (glm::vec2& uv : mesh.uvs)
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) {
      uv = glm::vec2(0);
      ++badUvs;
    }
  if (badNormals)
    warn(printable(path) + ": " + std::to_string(badNormals) +
         " vertex normal(s) NaN or infinite: their triangles are shaded flat");
  if (badUvs) warn(printable(path) + ": " + std::to_string(badUvs) + " texture coordinate(s) NaN or infinite: set to (0, 0)");
}

}  // namespace

TriangleMesh loadMesh(const std::string& path, const std::string& where) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(ErrorKind::Input, path + ": no such mesh file");
  Assimp::Importer importer;
  const aiScene& scene = readScene(importer, path);
  std::string ext = lowerExtension(path);
  bool gltf = ext == ".gltf" || ext == ".glb";
  LoadContext ctx{scene, path, std::filesystem::path(path).parent_path(), where};
  TriangleMesh mesh;
  mesh.source = path;
  for (unsigned i = 0; i < scene.mNumMaterials; ++i)
    mesh.materials.push_back(gltf ? gltfMaterial(*scene.mMaterials[i], ctx) : classicMaterial(*scene.mMaterials[i], ctx));
  if (mesh.materials.empty()) mesh.materials.emplace_back();
  gatherTriangles(scene, path, mesh);
  if (mesh.triangles.empty()) fail(ErrorKind::Input, path + ": the file has no triangles");
  repairAttributes(path, mesh);
  return mesh;
}

}  // namespace vkm
