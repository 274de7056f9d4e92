#pragma once
// The one place that decides what a scene needs from the shader. The FeatureSet becomes the
// shader's define preamble and keys the pipeline cache: scenes with equal features share a pipeline.
#include <array>
#include <string>
#include <vector>

#include "scene/scene_desc.h"
#include "shader/compiler.h"

namespace vkm {

enum class Precision { Float, Double };

struct PlacedScene;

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
  std::array<bool, 4> textures{};           // procedural patterns used, indexed by TextureKind
  uint32_t imageTextures = 0;               // distinct image textures (the sampler array's size)
  bool shadows = false;                     // some light casts shadows onto some primitive
  Precision precision = Precision::Float;
  bool multiView = false;                   // views tile the image (set by the renderer)
  std::string sdfCode;                      // generated GLSL of the scene's SDF objects (empty: none)
  bool softShadows = false;                 // some light has a penumbra and the scene SDF objects
  bool sdfCentralNormals = false;           // SDF normals by central differences (else tetrahedron)
  bool sdfStats = false;                    // count sphere-tracing steps per pixel (set by the renderer)
  bool aovs = false;                        // auxiliary outputs: position, normal, depth, albedo, id,
                                            // coverage (set by the renderer)
  bool transparentBackground = false;       // camera rays that miss add nothing (alpha; set by the renderer)
  bool meshes = false;                      // some mesh instance
  bool oneMeshInstance = false;             // exactly one (packets skip the top-level BVH)
  bool meshRayQuery = false;                // meshes through GL_EXT_ray_query (set by the renderer)
  bool meshTexels = false;                  // BVH nodes and triangles read as texel buffers (set by the
                                            // renderer; never with meshRayQuery)
  bool meshPackets = false;                 // the mesh instances traced in packets: render_packets.comp
                                            // (set by the renderer; needs meshTexels, float, 8-lane subgroups)
  bool backfaceCulling = false;             // some mesh triangle's material culls back faces
  bool constantKnobs = false;               // spp, max depth and SDF steps as specialization constants
                                            // (set by the renderer; default: run-time header values)
  bool runtimeCounts = false;               // primitive and light counts from the header (the über shader)
  bool refineList = false;                  // adaptive antialiasing's refinement pass (set by the renderer)
  bool oneSamplePass = false;               // a dispatch traces one sample, no sample loop (set by the
                                            // renderer on CPU devices)
  bool outputAddresses = false;             // per-pixel outputs through device addresses (set by the
                                            // renderer for images past maxStorageBufferRange)

  std::vector<ShaderDefine> defines() const;
  std::string describe() const;             // e.g. "sphere plane | point | shadows | float"
  bool operator==(const FeatureSet&) const = default;
};

// Rays a lane of a mesh packet (render_packets.comp): a subgroup of 8 traces an 8 x kPacketRays
// pixel block together. 1M-triangle benchmark, vkmarch bench: 2 rays a lane 446 ms, 4: 410; 8 is
// no faster than 4 (about 280 against 270 ms) and makes a larger shader to compile.
inline constexpr int kPacketRays = 4;

// Whether the scene's render can trace its meshes in packets: primary rays and direct light only
// (no reflection, transparency, SDF objects or Warn lights), float, one view, no step
// statistics, the BVH read as texels.
bool packetsFit(const FeatureSet& features);

FeatureSet analyseFeatures(const SceneDesc& scene, const PlacedScene& placed, Precision precision);

// The über shader's features for a scene: every analytic primitive kind (transformed too), light
// kind, material feature and procedural texture compiled in, counts read at run time, so every
// scene without SDF objects or meshes shares one pipeline (per precision and image-texture count).
// What is generated or chosen per scene stays the scene's: SDF code, mesh backend, image textures.
FeatureSet uberFeatures(FeatureSet scene);

}  // namespace vkm
