#include "support/mesh_files.h"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <memory>
#include <stdexcept>

namespace vkm::test {

void writeMeshFile(const TriangleMesh& mesh, const std::string& path, const std::string& formatId) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode();
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};

  const MaterialDesc& md = mesh.materials.at(0);
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1];
  auto* material = new aiMaterial();
  scene->mMaterials[0] = material;
  aiString name(md.name.empty() ? std::string("surface") : md.name);
  material->AddProperty(&name, AI_MATKEY_NAME);
  aiColor3D kd(float(md.color.x), float(md.color.y), float(md.color.z));
  aiColor3D ks(float(md.specularColor.x * md.ks), float(md.specularColor.y * md.ks), float(md.specularColor.z * md.ks));
  aiColor3D ka(float(md.color.x * md.ka), float(md.color.y * md.ka), float(md.color.z * md.ka));
  float shininess = float(md.shininess), opacity = float(1 - md.kt), ior = float(md.ior);
  material->AddProperty(&kd, 1, AI_MATKEY_COLOR_DIFFUSE);
  material->AddProperty(&ks, 1, AI_MATKEY_COLOR_SPECULAR);
  material->AddProperty(&ka, 1, AI_MATKEY_COLOR_AMBIENT);
  material->AddProperty(&shininess, 1, AI_MATKEY_SHININESS);
  material->AddProperty(&opacity, 1, AI_MATKEY_OPACITY);
  material->AddProperty(&ior, 1, AI_MATKEY_REFRACTI);

  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh*[1];
  auto* m = new aiMesh();
  scene->mMeshes[0] = m;
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(mesh.positions.size());
  m->mVertices = new aiVector3D[m->mNumVertices];
  if (!mesh.normals.empty()) m->mNormals = new aiVector3D[m->mNumVertices];
  if (!mesh.uvs.empty()) {
    m->mTextureCoords[0] = new aiVector3D[m->mNumVertices];
    m->mNumUVComponents[0] = 2;
  }
  for (unsigned v = 0; v < m->mNumVertices; ++v) {
    m->mVertices[v] = aiVector3D(mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z);
    if (m->mNormals) m->mNormals[v] = aiVector3D(mesh.normals[v].x, mesh.normals[v].y, mesh.normals[v].z);
    if (m->mTextureCoords[0]) m->mTextureCoords[0][v] = aiVector3D(mesh.uvs[v].x, mesh.uvs[v].y, 0);
  }
  m->mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3]{mesh.triangles[f].x, mesh.triangles[f].y, mesh.triangles[f].z};
  }
  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), formatId, path) != AI_SUCCESS)
    throw std::runtime_error(path + ": Assimp export failed: " + exporter.GetErrorString());
}

}  // namespace vkm::test
