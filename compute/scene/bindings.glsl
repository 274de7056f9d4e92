// The scene's buffers. Each array is declared only when the scene has that kind, so a shader holds
// exactly what its scene uses; the engine binds every binding regardless.
#ifndef VKM_BINDINGS_GLSL
#define VKM_BINDINGS_GLSL
#include "../common/precision.glsl"
#include "../shared/constants.h"
#include "../shared/structs.h"

// Per-kind and light counts: specialization constants (constant trip counts the driver unrolls),
// or, in the über shader (VKM_RUNTIME_COUNTS), the header's counts, so one pipeline serves every
// scene. VKM_KIND_COUNT(ID, Kind) is a kind's count either way (kSphereCount, ...).
#if VKM_RUNTIME_COUNTS
#define VKM_KIND_COUNT(ID, Kind) scene.kindCount##ID
#define kLightCount scene.lightCount
#else
#define VKM_KIND_COUNT(ID, Kind) k##Kind##Count
#define VKM_DECLARE_KIND_COUNT(ID, Kind, kind, KIND, array, ANCHOR) \
  layout(constant_id = VKM_SPEC_FIRST_KIND + ID) const uint k##Kind##Count = 0u;
VKM_ANALYTIC_KINDS(VKM_DECLARE_KIND_COUNT)
layout(constant_id = VKM_SPEC_LIGHT_COUNT) const uint kLightCount = 0u;
#endif
layout(constant_id = VKM_SPEC_SDF_COUNT) const uint kSdfCount = 0u;

layout(std140, set = 0, binding = VKM_BINDING_HEADER) uniform SceneHeaderBlock { SceneHeader scene; };

// Quality knobs: run-time values from the header, so a new value reuses the pipeline (no JIT).
// VKM_CONSTANT_KNOBS makes them specialization constants instead, to measure what that buys.
#if VKM_CONSTANT_KNOBS
layout(constant_id = VKM_SPEC_SAMPLES) const uint kSamplesPerPixel = 1u;
layout(constant_id = VKM_SPEC_MAX_DEPTH) const uint kMaxDepth = 0u;
layout(constant_id = VKM_SPEC_SDF_MAX_STEPS) const uint kSdfMaxSteps = 128u;
#else
#define kSamplesPerPixel scene.samplesPerPixel
#define kMaxDepth scene.maxDepth
#define kSdfMaxSteps scene.sdfMaxSteps
#endif
layout(std430, set = 0, binding = VKM_BINDING_PRIMITIVES) readonly buffer PrimitiveBuffer { Primitive primitives[]; };
layout(std430, set = 0, binding = VKM_BINDING_MATERIALS) readonly buffer MaterialBuffer { Material materials[]; };
layout(std430, set = 0, binding = VKM_BINDING_LIGHTS) readonly buffer LightBuffer { Light lights[]; };
// Each kind's records, declared only where the scene has that kind.
#define VKM_DECLARE_KIND_BUFFER(ID, Kind, kind, KIND, array, ANCHOR) \
  VKM_WHEN(VKM_HAS_##KIND)(layout(std430, set = 0, binding = VKM_BINDING_FIRST_KIND + ID) readonly buffer Kind##Buffer { Kind array[]; };)
VKM_ANALYTIC_KINDS(VKM_DECLARE_KIND_BUFFER)
#if VKM_HAS_SDF
layout(std430, set = 0, binding = VKM_BINDING_SDF_OBJECTS) readonly buffer SdfBuffer { SdfObject sdfObjects[]; };
#endif
#if VKM_MULTI_VIEW
layout(std430, set = 0, binding = VKM_BINDING_VIEWS) readonly buffer ViewBuffer { View views[]; };
#endif
#if VKM_IMAGE_TEXTURE_COUNT > 0
layout(set = 0, binding = VKM_BINDING_TEXTURES) uniform sampler2D imageTextures[VKM_IMAGE_TEXTURE_COUNT];
#endif
#if VKM_HAS_TRANSFORMS
layout(std430, set = 0, binding = VKM_BINDING_TRANSFORMS) readonly buffer TransformBuffer { Transform transforms[]; };
#endif

#endif
