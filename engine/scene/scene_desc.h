#pragma once
// Plain description of a scene as the user wrote it, after parsing and validation. Every element
// remembers where it came from (file and JSON pointer) so later stages can report errors too.
#include <glm/glm.hpp>

#include "desc/camera_desc.h"
#include "desc/light_desc.h"
#include "desc/material_desc.h"
#include "mesh/bvh.h"
#include "scene/sdf.h"
#include "shared/primitive_kinds.h"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vkm {

struct TriangleMesh;

// The analytic kinds, from the table the shaders share (compute/shared/primitive_kinds.h).
enum class PrimitiveKind : uint32_t {
#define VKM_KIND_ENUMERATOR(ID, Kind, kind, KIND, array, ANCHOR) Kind = ID,
  VKM_ANALYTIC_KINDS(VKM_KIND_ENUMERATOR)
#undef VKM_KIND_ENUMERATOR
};
inline constexpr size_t kPrimitiveKindCount = VKM_PRIM_KIND_COUNT;
// By id: the JSON "type" ("sphere", ...) and the shader defines' suffix ("SPHERE": VKM_HAS_SPHERE).
inline constexpr std::array<const char*, kPrimitiveKindCount> kPrimitiveKindNames = {
#define VKM_KIND_NAME(ID, Kind, kind, KIND, array, ANCHOR) #kind,
    VKM_ANALYTIC_KINDS(VKM_KIND_NAME)
#undef VKM_KIND_NAME
};
inline constexpr std::array<const char*, kPrimitiveKindCount> kPrimitiveKindDefineNames = {
#define VKM_KIND_DEFINE(ID, Kind, kind, KIND, array, ANCHOR) #KIND,
    VKM_ANALYTIC_KINDS(VKM_KIND_DEFINE)
#undef VKM_KIND_DEFINE
};
inline const char* primitiveKindName(PrimitiveKind kind) { return kPrimitiveKindNames[static_cast<size_t>(kind)]; }

// A primitive in its own placement (centre, axis, ...) followed by an affine worldFromObject
// transform (identity unless the scene gives one).
struct PrimitiveDesc {
  PrimitiveKind kind = PrimitiveKind::Sphere;
  std::string where;                // JSON pointer, e.g. /objects/3
  uint32_t material = 0;            // index into SceneDesc::materials
  // Each kind's fields (scene/kinds/KIND.cpp reads and places them):
  glm::dvec3 center{0};             // sphere, disk; box centre; plane point; cylinder, cone, capsule base
  glm::dvec3 normal{0, 1, 0};       // plane, disk
  glm::dvec3 size{1};               // box edge lengths
  glm::dvec3 axis{0, 1, 0};         // cylinder, cone, capsule (from the base at `center`)
  double radius = 1;                // sphere, disk, cylinder, capsule; cone base radius
  double topRadius = 0;             // cone
  double height = 1;                // cylinder, cone; capsule segment length
  glm::dmat4 worldFromObject{1.0};
  // A light's shape (LightDesc::shape): the shadow rays of that light pass through it, and those
  // of every light when it casts no shadows.
  uint32_t shapeOfLight = kNotALightShape;
  bool castsShadows = true;
  static constexpr uint32_t kNotALightShape = 0xffffffffu;
};

enum class SdfNormals : uint32_t { Tetrahedron, Central };
enum class SamplerKind : uint32_t { Stratified, Regular, Sobol };  // VKM_SAMPLER_*

struct QualityDesc {
  uint32_t maxDepth = 5;            // secondary bounces (reflection, refraction) per camera ray
  double minContribution = 1e-3;    // secondary rays whose weight falls below this are not traced
  uint32_t sdfMaxSteps = 128;       // sphere-tracing steps per ray and SDF object
  double sdfThreshold = 1e-4;       // hit when the distance is below this times t (pixel footprint)
  double sdfMaxDistance = 1e4;      // marching stops this far along a ray
  double sdfRelaxation = 1.5;       // over-relaxation omega of enhanced sphere tracing (1: plain)
  double sdfThresholdAbsolute = 0;  // and never below this (world units)
  SdfNormals sdfNormals = SdfNormals::Tetrahedron;  // 4 evaluations, or central differences (6)
  bool sdfBounds = true;            // march only inside each object's bounding volume
  BvhQuality bvhQuality = BvhQuality::Balanced;  // mesh BVH: faster build or faster traversal
  uint32_t bvhWidth = 4;            // children a mesh BVH node: 4 (quantised BvhWideNode) or 2 (BvhNode)
  double lightCutoff = 0;           // point and spot lights weaker than this at a point are skipped there (0: never)
  uint32_t seed = 0;                // decorrelates sample sequences: renders with different seeds share no positions
  SamplerKind sampler = SamplerKind::Stratified;  // where a pixel's samples lie
  // Adaptive antialiasing: pixels whose colour differs from a neighbour's by more than the
  // threshold (largest of rgb, display range) get aaSamples more samples (0: off).
  double aaThreshold = 0;
  uint32_t aaSamples = 16;
};

// Where a mesh's triangles come from: a file (path resolved against the scene's folder) or a
// generator with its parameters.
struct MeshSource {
  enum class Kind { File, Icosphere, TorusKnot };
  Kind kind = Kind::File;
  std::string path;
  uint32_t subdivisions = 3;                // icosphere
  uint32_t triangles = 100000, p = 2, q = 3;  // torus knot
  double radius = 1, tube = 0.3;
  std::string where;                        // the JSON pointer of the object that names it first
};

// A mesh loaded once however many instances place it: described by the parse, loaded by
// buildScene (mesh and materials are empty until then).
struct MeshDesc {
  MeshSource from;
  std::string source;                       // file path or generator description (the loaded mesh's)
  std::shared_ptr<const TriangleMesh> mesh;
  std::vector<uint32_t> materials;          // the mesh's materials -> SceneDesc::materials
};

struct MeshInstanceDesc {
  std::string where;
  uint32_t mesh = 0;                        // into SceneDesc::meshes
  glm::dmat4 worldFromObject{1.0};
  std::optional<uint32_t> material;         // overrides every triangle's
};

// A camera or lights a scene file takes from a model file ("from": "FILE" or "FILE#NAME"): the parse
// records the reference and buildScene reads the file.
struct ModelReference {
  std::string where;  // JSON pointer of the object holding "from"
  std::string text;   // the field as written: FILE (relative to the scene's folder) or FILE#NAME
};

struct CameraFromModel {
  ModelReference from;
  CameraEdit edit;  // the scene's own camera fields, over the model's camera
};

struct LightsFromModel {
  ModelReference from;
  size_t at = 0;               // they go before SceneDesc::lights[at], in the file's order
  double intensityScale = 1;
  bool castsShadows = true;
};

struct SceneDesc {
  std::string file;                 // path, or "<built-in default scene>"
  // The world point at coordinate 0 of every position here: 0 as loaded; the renderer moves it to
  // the camera (cameraRelative) so float keeps its precision near the camera however far the
  // scene lies from the world's origin. SDF objects are the exception: their trees stay in world
  // coordinates and the packer moves their bounds (their code is anchored at the bound).
  glm::dvec3 origin{0};
  CameraDesc camera;
  uint32_t width = 1280, height = 720;
  uint32_t samplesPerPixel = 1;
  glm::dvec3 background{0.05, 0.05, 0.08};
  glm::dvec3 ambient{1.0};          // I_a
  QualityDesc quality;
  std::vector<MaterialDesc> materials;
  std::vector<PrimitiveDesc> primitives;
  std::vector<SdfObjectDesc> sdfObjects;  // ids after every analytic primitive
  std::vector<MeshDesc> meshes;
  std::vector<MeshInstanceDesc> meshInstances;  // ids after the SDF objects
  std::vector<LightDesc> lights;
  std::optional<CameraFromModel> cameraFromModel;  // until built: then `camera` is it
  std::vector<LightsFromModel> lightsFromModels;   // until built: then in `lights`
  bool built = false;  // buildScene ran: model cameras and lights read, meshes loaded, step scales derived, light shapes added
};

}  // namespace vkm
