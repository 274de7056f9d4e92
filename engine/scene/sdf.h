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
  // Unary nodes with one child: displacement by noise, and domain deformations.
  Displace, Repeat, Twist, Bend,
};

// Bounds of the gradient noise that `displace` adds (compute/shared/hash_noise.h, noise3 below):
// |noise| <= 1 and |grad noise| <= kNoiseLipschitz (measured 2.95 over 2e7 random points and
// directions; the margin is deliberate).
inline constexpr double kNoiseMax = 1.0;
inline constexpr double kNoiseLipschitz = 3.5;

struct SdfNode {
  SdfOp op = SdfOp::Sphere;
  std::string where;
  // Primitive parameters (meaning per op; see scenes/README.md).
  double radius = 1, height = 1, major = 1, minor = 0.25, offset = 0;
  glm::dvec3 size{1}, a{0}, b{0, 1, 0}, normal{0, 1, 0}, radii{1};
  double k = 0.1;                  // smooth operations' blend radius
  double round = 0, onion = 0;     // rounding (inflate) and shell thickness, applied to the node
  glm::dmat4 worldFromLocal{1.0};  // the node's transform
  std::vector<SdfNode> children;   // operations; the unary nodes have exactly one
  // displace: amplitude * sum over octaves of 2^-i noise(2^i frequency p)
  double amplitude = 0.1, frequency = 1;
  uint32_t octaves = 1;
  // repeat: the period per axis (0: not repeated along it) and copies per axis (0: infinite)
  glm::dvec3 period{0};
  glm::uvec3 count{0};
  double rate = 0;                 // twist: radians per unit of y; bend: radians per unit of x
  double stepScale = 0;            // declared 1 / Lipschitz constant of the node (0: derived)
  bool isPrimitive() const { return op < SdfOp::Union; }
  bool isUnary() const { return op >= SdfOp::Displace; }
};

struct SdfObjectDesc {
  std::string where;
  uint32_t material = 0;
  SdfNode root;
  // The march's step factor: the object's declared step_scale, lowered by the loader to what its
  // deformations and displacements need (sdfStepScale).
  double stepScale = 1;
};

// The factor every sphere-tracing step of the object is scaled by: the object's declared
// step_scale, and 1 / L for the Lipschitz constant L its deformations and displacements give it
// inside its bound (a node's own step_scale overrides what is derived for it).
double sdfStepScale(const SdfObjectDesc& object, const std::string& file);

struct BoundingSphere {
  glm::dvec3 center{0};
  double radius = -1;              // < 0: unbounded
};

// Limits on SDF trees, checked while parsing: a tree's generated shader code grows with its nodes
// (and llvmpipe's JIT with the code), and the CPU passes over a tree recurse.
inline constexpr uint32_t kMaxSdfDepth = 32;   // nodes on the path from a shape's root to a leaf
inline constexpr uint32_t kMaxSdfNodes = 256;  // nodes in a scene, every SDF object's together

// Parses the "shape" tree of an SDF object; `sceneNodes` counts the scene's SDF nodes so far.
SdfNode parseSdfNode(const Json& node, const std::string& pointer, const std::string& file, uint32_t& sceneNodes);

BoundingSphere sdfBound(const SdfNode& node);

// The world point an object's generated code measures from: its bound's centre (0 when unbounded).
// The GPU record's bound centre is that point in the scene's coordinates.
glm::dvec3 sdfAnchor(const SdfObjectDesc& object);

// GLSL: one function per object (of the point relative to its anchor) and
// `real sdfDistance(uint object, vec3r p)`, which reads the anchors from the objects' records.
std::string generateSdfCode(const std::vector<SdfObjectDesc>& objects);

// The exact distance of an SDF tree at p, evaluated on the CPU with the same formulas (tests and
// tools); a bound where the GPU code is a bound.
double evaluateSdf(const SdfNode& node, glm::dvec3 p);

// The gradient noise of compute/shared/hash_noise.h (the shaders' own text), in double.
double noise3(glm::dvec3 p);

}  // namespace vkm
