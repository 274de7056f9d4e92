#pragma once
// Plain description of a scene as the user wrote it, after parsing and validation. Every element
// remembers where it came from (file and JSON pointer) so later stages can report errors too.
#include <glm/glm.hpp>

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

struct CameraDesc {
  glm::dvec3 position{0, 1, 5};
  glm::dvec3 lookAt{0, 0, 0};
  glm::dvec3 up{0, 1, 0};
  double fovY = 45;  // vertical field of view, degrees
};

enum class SpecularModel : uint32_t { Phong, Blinn };
enum class FresnelMode : uint32_t { None, Schlick, Dielectric, Conductor };

enum class TextureKind : uint32_t { None, Checker, Stripes, Noise, Image };
enum class TextureFilter : uint32_t { Nearest, Bilinear, Trilinear };
enum class TextureTarget : uint32_t { Diffuse, Specular, Transparency };

struct TextureDesc {
  TextureKind kind = TextureKind::None;
  TextureTarget target = TextureTarget::Diffuse;
  glm::dvec3 color{0.1};        // where the pattern is 1
  glm::dvec2 scale{1, 1};       // cells per unit of u, v
  glm::dvec2 offset{0, 0};
  // Image textures.
  std::string file;             // resolved against the scene file's folder
  std::string where;            // JSON pointer of the texture, for load errors
  // An image a model file holds (a .glb's textures): its encoded bytes (PNG, JPEG), read from
  // memory; `file` then names it (MODEL#texture N.EXT).
  std::shared_ptr<const std::vector<unsigned char>> embedded;
  TextureFilter filter = TextureFilter::Trilinear;
  bool clamp = false;           // wrap (repeat) by default
};

struct MaterialDesc {
  std::string name;
  glm::dvec3 color{0.8};          // diffuse colour C
  glm::dvec3 specularColor{1.0};  // S
  double ka = 0.1, kd = 0.9, ks = 0.0, shininess = 32;
  SpecularModel specularModel = SpecularModel::Phong;
  FresnelMode fresnel = FresnelMode::None;  // W(theta) = k_s, or k_s * F(theta)
  glm::dvec3 f0{0.04};                      // Schlick
  glm::dvec3 conductorN{1.0}, conductorK{0.0};
  double ior = 1.5;                         // dielectric Fresnel and refraction
  double kr = 0, kt = 0;                    // mirror reflection, transparency
  glm::dvec3 absorption{0.0};               // Beer-Lambert coefficient inside, per unit length
  TextureDesc texture;
  bool cullBackFaces = false;               // mesh triangles seen from behind are not hit
  glm::dvec3 emission{0.0};                 // E: radiance the surface adds where a ray sees it
  glm::dvec3 emissionSide{0.0};             // unit normal of the one side that emits (0: every side)
};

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
  glm::dvec3 center{0};             // sphere, disk; box centre
  glm::dvec3 normal{0, 1, 0};       // plane, disk
  glm::dvec3 size{1};               // box edge lengths
  glm::dvec3 axis{0, 1, 0};         // cylinder, cone (base at `center`)
  double radius = 1;                // sphere, disk, cylinder; cone base radius
  double topRadius = 0;             // cone
  double height = 1;                // cylinder, cone
  glm::dmat4 worldFromObject{1.0};
  // A light's shape (LightDesc::shape): the shadow rays of that light pass through it, and those
  // of every light when it casts no shadows.
  uint32_t shapeOfLight = kNotALightShape;
  bool castsShadows = true;
  static constexpr uint32_t kNotALightShape = 0xffffffffu;
};

enum class LightKind : uint32_t { Point, Directional, Spot, Warn };

enum class LightShapeKind : uint32_t { None, Sphere, Disk, Panel };

struct LightShapeDesc {
  LightShapeKind kind = LightShapeKind::None;
  double radius = 0.1;              // sphere, disk
  bool twoSided = false;            // disk, panel: both sides emit (else the side the light faces)
  bool castsShadows = true;         // on the other lights' shadow rays
  // A material of the scene's for the shape to reflect other lights with (its emission is the
  // light's intensity either way); none: the shape only emits.
  std::optional<uint32_t> material;
  uint32_t primitive = 0;           // its index in SceneDesc::primitives (set by addLightShapes)
};

struct LightDesc {
  LightKind kind = LightKind::Point;
  std::string where;
  glm::dvec3 position{0, 10, 0};
  glm::dvec3 direction{0, -1, 0};   // unit, the direction the light travels
  glm::dvec3 intensity{1.0};
  glm::dvec3 attenuation{1, 0, 0};  // a0, a1, a2
  double coneAngle = 30;            // spot: half-angle theta_l, degrees
  double coneExponent = 1;          // spot: a of cos^a(phi); Warn: p of cos^p(phi)
  // Warn: a rectangle of `size` centred at `position`, facing `direction`, its own x axis `right`.
  glm::dvec2 size{1, 1};
  glm::dvec3 right{1, 0, 0};        // unit, perpendicular to direction
  glm::uvec2 grid{4, 4};
  uint32_t samples = 0;             // Warn: grid points shadow-tested per camera sample (0: all)
  double cutoff = 90;               // cone cut-off half-angle, degrees (90: none)
  glm::dvec3 flapMin{-1e30}, flapMax{1e30};  // in the light's frame: x along right, z along direction
  bool castsShadows = true;
  double penumbra = 0;              // > 0: soft shadows from SDF occluders, penumbra factor k (larger: harder)
  // What a camera or mirror sees of the light: nothing by default; a sphere or disk (point and spot
  // lights) or the emitter panel (Warn), added to the scene as a primitive that emits.
  LightShapeDesc shape;
};

enum class SdfNormals : uint32_t { Tetrahedron, Central };
enum class BvhBuildQuality : uint32_t { Fast, Balanced, High };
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
  BvhBuildQuality bvhQuality = BvhBuildQuality::Balanced;  // mesh BVH: faster build or faster traversal
  double lightCutoff = 0;           // point and spot lights weaker than this at a point are skipped there (0: never)
  uint32_t seed = 0;                // decorrelates sample sequences: renders with different seeds share no positions
  SamplerKind sampler = SamplerKind::Stratified;  // where a pixel's samples lie
  // Adaptive antialiasing: pixels whose colour differs from a neighbour's by more than the
  // threshold (largest of rgb, display range) get aaSamples more samples (0: off).
  double aaThreshold = 0;
  uint32_t aaSamples = 16;
};

// A mesh loaded once however many instances place it.
struct MeshDesc {
  std::string source;                       // file path or generator description
  std::shared_ptr<const TriangleMesh> mesh;
  std::vector<uint32_t> materials;          // the mesh's materials -> SceneDesc::materials
};

struct MeshInstanceDesc {
  std::string where;
  uint32_t mesh = 0;                        // into SceneDesc::meshes
  glm::dmat4 worldFromObject{1.0};
  std::optional<uint32_t> material;         // overrides every triangle's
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
};

}  // namespace vkm
