#pragma once
// Mesh files through Assimp: OBJ (+MTL), PLY (ASCII and binary), glTF 2.0 (.gltf, .glb) and the
// other formats Assimp reads. Node transforms are baked in, polygons triangulated; normals and UVs
// are taken when the file has them (no normals: flat shading). Materials map onto the classic
// model (see scenes/README.md, "Meshes").
#include <string>

#include "mesh/triangle_mesh.h"

namespace vkm {

// Throws Error(Input) naming the file and Assimp's reason. Textures are looked for as other tools
// write their paths (Windows separators, any letter case, beside the model); one not found is a
// warning, prefixed with `where` (e.g. "scene.json: /objects/1/file") or else the path, and the
// material keeps its base colour. A .glb's own images are read from memory.
TriangleMesh loadMesh(const std::string& path, const std::string& where = "");

// Whether the path names a model file Assimp reads (by its extension; .json is a scene).
bool isMeshFile(const std::string& path);

}  // namespace vkm
