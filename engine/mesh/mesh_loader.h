#pragma once
// Mesh files through Assimp: OBJ (+MTL), PLY (ASCII and binary), glTF 2.0 (.gltf, .glb) and the
// other formats Assimp reads. Node transforms are baked in, polygons triangulated; normals and UVs
// are taken when the file has them (no normals: flat shading). Materials map onto the classic
// model (see scenes/README.md, "Meshes").
#include <string>

#include "mesh/triangle_mesh.h"

namespace vkm {

// Throws Error(Input) naming the file and Assimp's reason.
TriangleMesh loadMesh(const std::string& path);

}  // namespace vkm
