#pragma once
// The one place that decides what a scene needs from the shader (FeatureSet, facts of the scene)
// and how a render compiles it (ShaderPlan: those facts and the renderer's choices).
#include <array>
#include <string>
#include <vector>

#include "scene/scene_desc.h"
#include "shader/compiler.h"

namespace vkm {

enum class Precision { Float, Double };

struct PlacedScene;

// What a scene contains that shapes its shader, from its description alone: kinds, lights,
// material features, textures, the generated SDF code, meshes. No device or output choice.
struct FeatureSet {
  std::array<bool, kPrimitiveKindCount> primitiveKinds{};     // indexed by PrimitiveKind
  std::array<bool, kPrimitiveKindCount> transformedKinds{};   // kinds with at least one object-space record
  bool pointLights = false;
  bool directionalLights = false;
  bool spotLights = false;
  bool warnLights = false;
  bool blinn = false;                       // some material uses (N.H)^n
  bool emission = false;                    // some material emits (E > 0)
  bool lightShapes = false;                 // some primitive is a light's shape or casts no shadows
  std::array<bool, 4> fresnel{};            // W(theta) kinds used, indexed by FresnelMode
  bool reflection = false;                  // some k_r > 0 (and max_depth > 0)
  bool transparency = false;                // some k_t > 0
  bool absorption = false;                  // some transparent material absorbs
  bool texturedTransparency = false;        // some transparent material's k_t is textured (target transparency)
  std::array<bool, 4> textures{};           // procedural patterns used, indexed by TextureKind
  uint32_t imageTextures = 0;               // distinct image textures (the sampler array's size)
  bool shadows = false;                     // some light casts shadows onto some primitive
  std::string sdfCode;                      // generated GLSL of the scene's SDF objects (empty: none)
  bool softShadows = false;                 // some light has a penumbra and the scene SDF objects
  bool sdfCentralNormals = false;           // SDF normals by central differences (else tetrahedron)
  bool meshes = false;                      // some mesh instance
  bool oneMeshInstance = false;             // exactly one (packets skip the top-level BVH)
  bool meshWideNodes = false;               // bottom levels of 4-wide nodes (quality.bvh_width 4)
  bool backfaceCulling = false;             // some mesh triangle's material culls back faces
  bool operator==(const FeatureSet&) const = default;
};

// How one render compiles its scene: the scene's features and the renderer's choices for the
// device and the outputs asked for. It becomes the shader's define preamble and keys the pipeline
// cache: renders with equal plans share a pipeline.
struct ShaderPlan : FeatureSet {
  Precision precision = Precision::Float;
  bool multiView = false;                   // views tile the image
  bool sdfStats = false;                    // count sphere-tracing steps per pixel
  bool aovs = false;                        // auxiliary outputs: position, normal, depth, albedo, id, coverage
  bool transparentBackground = false;       // camera rays that miss add nothing (alpha)
  bool meshRayQuery = false;                // meshes through GL_EXT_ray_query
  bool meshTexels = false;                  // BVH nodes and triangles read as texel buffers (never with
                                            // meshRayQuery)
  bool meshPackets = false;                 // the mesh instances traced in packets: render_packets.comp
                                            // (needs meshTexels, float, 8-lane subgroups)
  bool constantKnobs = false;               // spp, max depth and SDF steps as specialization constants
                                            // (default: run-time header values)
  bool runtimeCounts = false;               // primitive and light counts from the header (the über shader)
  bool refineList = false;                  // adaptive antialiasing's refinement pass
  bool oneSamplePass = false;               // a dispatch traces one sample, no sample loop (CPU devices)
  bool outputAddresses = false;             // per-pixel outputs through device addresses (images past
                                            // maxStorageBufferRange)

  // Derived: the shader counts sphere-tracing steps (asked for, and there is something to march);
  // the per-pixel outputs are bindings (else reached by device address).
  bool countsSdfSteps() const { return sdfStats && !sdfCode.empty(); }
  bool outputsBound() const { return !outputAddresses; }

  std::vector<ShaderDefine> defines() const;
  std::string describe() const;             // e.g. "sphere plane | point | shadows | float"
  bool operator==(const ShaderPlan&) const = default;
};

// Rays a lane of a mesh packet (render_packets.comp): a subgroup of 8 traces an 8 x kPacketRays
// pixel block together. 1M-triangle benchmark, vkmarch bench: 2 rays a lane 446 ms, 4: 410; 8 is
// no faster than 4 (about 280 against 270 ms) and makes a larger shader to compile.
inline constexpr int kPacketRays = 4;

// Whether the scene's render can trace its meshes in packets: primary rays and direct light only
// (no reflection, transparency, SDF objects or Warn lights), float, one view, no step
// statistics, the BVH read as texels.
bool packetsFit(const ShaderPlan& plan);

FeatureSet analyseFeatures(const SceneDesc& scene, const PlacedScene& placed);

// The plan a render starts from: the scene's features in `precision`, every choice at its default.
ShaderPlan scenePlan(const SceneDesc& scene, const PlacedScene& placed, Precision precision);

// The über shader's features for a scene: every analytic primitive kind (transformed too), light
// kind, material feature and procedural texture compiled in, counts read at run time, so every
// scene without SDF objects or meshes shares one pipeline (per precision and image-texture count).
// What is generated or chosen per scene stays the scene's: SDF code, mesh backend, image textures.
ShaderPlan uberFeatures(ShaderPlan plan);

}  // namespace vkm
