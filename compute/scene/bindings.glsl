// The scene's buffers. Each array is declared only when the scene has that kind, so a shader holds
// exactly what its scene uses; the engine binds every binding regardless.
#ifndef VKM_BINDINGS_GLSL
#define VKM_BINDINGS_GLSL
#include "../common/precision.glsl"
#include "../shared/constants.h"
#include "../shared/structs.h"

// Per-kind and light counts: specialization constants (constant trip counts the driver unrolls),
// or, in the über shader (VKM_RUNTIME_COUNTS), the header's counts, so one pipeline serves every
// scene.
#if VKM_RUNTIME_COUNTS
#define kSphereCount scene.sphereCount
#define kPlaneCount scene.planeCount
#define kBoxCount scene.boxCount
#define kDiskCount scene.diskCount
#define kCylinderCount scene.cylinderCount
#define kConeCount scene.coneCount
#define kLightCount scene.lightCount
#else
layout(constant_id = VKM_SPEC_SPHERE_COUNT) const uint kSphereCount = 0u;
layout(constant_id = VKM_SPEC_PLANE_COUNT) const uint kPlaneCount = 0u;
layout(constant_id = VKM_SPEC_BOX_COUNT) const uint kBoxCount = 0u;
layout(constant_id = VKM_SPEC_DISK_COUNT) const uint kDiskCount = 0u;
layout(constant_id = VKM_SPEC_CYLINDER_COUNT) const uint kCylinderCount = 0u;
layout(constant_id = VKM_SPEC_CONE_COUNT) const uint kConeCount = 0u;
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
#if VKM_HAS_SPHERE
layout(std430, set = 0, binding = VKM_BINDING_SPHERES) readonly buffer SphereBuffer { Sphere spheres[]; };
#endif
#if VKM_HAS_PLANE
layout(std430, set = 0, binding = VKM_BINDING_PLANES) readonly buffer PlaneBuffer { Plane planes[]; };
#endif
#if VKM_HAS_BOX
layout(std430, set = 0, binding = VKM_BINDING_BOXES) readonly buffer BoxBuffer { Box boxes[]; };
#endif
#if VKM_HAS_DISK
layout(std430, set = 0, binding = VKM_BINDING_DISKS) readonly buffer DiskBuffer { Disk disks[]; };
#endif
#if VKM_HAS_CYLINDER
layout(std430, set = 0, binding = VKM_BINDING_CYLINDERS) readonly buffer CylinderBuffer { Cylinder cylinders[]; };
#endif
#if VKM_HAS_CONE
layout(std430, set = 0, binding = VKM_BINDING_CONES) readonly buffer ConeBuffer { Cone cones[]; };
#endif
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
