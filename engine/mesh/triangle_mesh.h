#pragma once
// A triangle mesh as loaded from a file or generated: indexed vertices with optional normals and
// texture coordinates, a material per triangle, and the file's materials mapped onto the classic
// model. Object space; instances place it.
#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "desc/material_desc.h"

namespace vkm {

struct TriangleMesh {
  std::string source;                     // the file, or the generator's description
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;         // per vertex; empty: flat shading. A zero normal: flat there
  std::vector<glm::vec2> uvs;             // per vertex; empty: none (u = v = 0)
  std::vector<glm::uvec3> triangles;      // vertex indices, counter-clockwise seen from the front
  std::vector<uint32_t> triangleMaterial; // per triangle, into `materials`
  std::vector<MaterialDesc> materials;    // at least one

  size_t triangleCount() const { return triangles.size(); }
};

}  // namespace vkm
