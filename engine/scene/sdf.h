#pragma once
// Signed-distance objects: an expression tree of SDF primitives and operations per object, parsed
// from the scene with JSON locations, bounded by a sphere, and turned into GLSL that the shader
// includes as generated/scene.glsl, so the shader holds exactly the scene's SDF code.
#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

#include "scene/json_reader.h"

namespace vkm {

enum class SdfOp {
  Sphere, Box, RoundBox, Torus, Capsule, Cylinder, Cone, Ellipsoid, Plane, HexPrism,
  Union, Intersection, Subtraction, SmoothUnion, SmoothIntersection, SmoothSubtraction,
};

struct SdfNode {
  SdfOp op = SdfOp::Sphere;
  std::string where;
  // Primitive parameters (meaning per op; see scenes/README.md).
  double radius = 1, height = 1, major = 1, minor = 0.25, offset = 0;
  glm::dvec3 size{1}, a{0}, b{0, 1, 0}, normal{0, 1, 0}, radii{1};
  double k = 0.1;                  // smooth operations' blend radius
  double round = 0, onion = 0;     // rounding (inflate) and shell thickness, applied to the node
  glm::dmat4 worldFromLocal{1.0};  // the node's transform
  std::vector<SdfNode> children;   // operations
  bool isPrimitive() const { return op < SdfOp::Union; }
};

struct SdfObjectDesc {
  std::string where;
  uint32_t material = 0;
  SdfNode root;
  double stepScale = 1;            // < 1 when the distance may overestimate (declared by the user)
};

struct BoundingSphere {
  glm::dvec3 center{0};
  double radius = -1;              // < 0: unbounded
};

// Parses the "shape" tree of an SDF object.
SdfNode parseSdfNode(const Json& node, const std::string& pointer, const std::string& file);

BoundingSphere sdfBound(const SdfNode& node);

// GLSL: one function per object and `real sdfDistance(uint object, vec3r p)`.
std::string generateSdfCode(const std::vector<SdfObjectDesc>& objects);

// The exact distance of an SDF tree at p, evaluated on the CPU with the same formulas (tests and
// tools); a bound where the GPU code is a bound.
double evaluateSdf(const SdfNode& node, glm::dvec3 p);

}  // namespace vkm
