#pragma once
// Procedural test meshes at any size, so no large file is committed: a subdivided icosphere and a
// (p, q) torus-knot tube. Both are closed, with shared vertices (watertight), smooth normals and UVs.
#include <cstdint>

#include "mesh/triangle_mesh.h"

namespace vkm {

// 20 * 4^subdivisions triangles on the unit sphere, scaled by `radius`.
TriangleMesh icosphere(uint32_t subdivisions, double radius = 1.0);

// About `triangles` triangles (2 * tubular * radial) around the (p, q) torus knot of the given
// radius, a tube of radius `tube`.
TriangleMesh torusKnot(uint64_t triangles, uint32_t p = 2, uint32_t q = 3, double radius = 1.0, double tube = 0.3);

}  // namespace vkm
