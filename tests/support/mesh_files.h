#pragma once
// Writes a TriangleMesh to a file through Assimp's exporter (OBJ + MTL, PLY ASCII or binary, glTF
// or GLB), so loader tests read real files without any committed to the repository.
#include <string>

#include "mesh/triangle_mesh.h"

namespace vkm::test {

// formatId: Assimp's exporter id: "obj", "ply", "plyb", "gltf2", "glb2". The mesh's first material
// is written as its only one.
void writeMeshFile(const TriangleMesh& mesh, const std::string& path, const std::string& formatId);

}  // namespace vkm::test
