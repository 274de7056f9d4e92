// Constants shared by the C++ engine and the GLSL shaders. Plain macros so that both languages read
// the same numbers (GLSL layout qualifiers need them as literal constant expressions).
#ifndef VKM_SHARED_CONSTANTS_H
#define VKM_SHARED_CONSTANTS_H
#include "primitive_kinds.h"

// Workgroup shape of every image-space pass; 8x8 fills lavapipe's 8-wide SIMD and GPUs alike.
#define VKM_WORKGROUP_X 8
#define VKM_WORKGROUP_Y 8
// Workgroup size of one-dimensional passes (probes, tests).
#define VKM_WORKGROUP_LINEAR 64

// Descriptor set 0 bindings of the render pass.
#define VKM_BINDING_OUTPUT     0  // vec4[] per pixel, row-major: sum of samples (rgb), rays traced (w)
#define VKM_BINDING_HEADER     1  // uniform SceneHeader
#define VKM_BINDING_PRIMITIVES 2  // Primitive[]
#define VKM_BINDING_TRANSFORMS 9  // Transform[]
#define VKM_BINDING_MATERIALS  10 // Material[]
#define VKM_BINDING_LIGHTS     11 // Light[]
#define VKM_BINDING_COUNTERS   12 // uint[]: VKM_COUNTER_COUNT counters per dispatch slot
// Bindings used only by probe shaders (tests): rays in, results out.
#define VKM_BINDING_PROBE_INPUT  13
#define VKM_BINDING_PROBE_OUTPUT 14
// Image textures: sampler2D[VKM_IMAGE_TEXTURE_COUNT], bound only when the scene has any.
#define VKM_BINDING_TEXTURES     15
// Multi-view renders (many small views of one scene as tiles of one image): View[].
#define VKM_BINDING_VIEWS        16
// Signed-distance objects: SdfObject[] (their code is generated per scene).
#define VKM_BINDING_SDF_OBJECTS  17
// uvec4[] per pixel (VKM_SDF_STATS builds): x sphere-tracing steps, y marches, z marches that
// ended at the step limit, w the most steps of one march
#define VKM_BINDING_SDF_STATS    18
#define VKM_BINDING_MESH_INSTANCES 19  // MeshInstance[]
#define VKM_BINDING_MESH_TLAS      20  // BvhNode[]: the top level, over instances
#define VKM_BINDING_MESH_AS        21  // accelerationStructureEXT (the ray-query mesh backend)
#define VKM_BINDING_MESH_NODE_TEXELS     22  // textureBuffer, RGBA32F: BvhNode[] as 4 texels each (VKM_MESH_TEXELS)
#define VKM_BINDING_MESH_TRIANGLE_TEXELS 23  // textureBuffer, RGBA32F: MeshTriangle[] as 3 texels each
// Adaptive antialiasing's refinement pass (VKM_REFINE_LIST builds): uint count, then the pixels it
// shades (x | y << 16), dispatched as a grid VKM_REFINE_ROW wide so refined pixels are dense.
#define VKM_BINDING_REFINE_LIST 24
#define VKM_REFINE_ROW 256
// Auxiliary outputs (VKM_AOVS builds): vec4[3] per pixel, laid out in scene/aov.glsl.
#define VKM_BINDING_AOVS 25
// Each analytic kind's records (primitive_kinds.h): Sphere[] at VKM_BINDING_FIRST_KIND + 0, ...
#define VKM_BINDING_FIRST_KIND 32

// Specialization constant ids: per-scene counts become pipeline constants, so loops over the
// scene's primitives and lights have constant trip counts and the driver unrolls them. The shader
// source (and its SPIR-V) stays shared by every scene with the same features.
#define VKM_SPEC_LIGHT_COUNT    0
#define VKM_SPEC_SAMPLES        1  // samples per pixel of the frame
#define VKM_SPEC_MAX_DEPTH      2  // secondary bounces a camera ray may spawn (reflection, refraction)
#define VKM_SPEC_SDF_COUNT      3  // signed-distance objects
#define VKM_SPEC_SDF_MAX_STEPS  4  // sphere-tracing steps per ray and object
#define VKM_SPEC_FIRST_KIND     5  // each analytic kind's record count: VKM_SPEC_FIRST_KIND + its id
#define VKM_SPEC_COUNT          (VKM_SPEC_FIRST_KIND + VKM_PRIM_KIND_COUNT)

// Capacity of the explicit stack of secondary rays; the deepest max_depth is one less.
#define VKM_RAY_STACK_SIZE 16

// Primitive kinds (VKM_PRIM_KIND_COUNT, VKM_PRIM_SDF, VKM_PRIM_MESH): primitive_kinds.h.

// BVH child references (BvhNode, BvhWideNode): an interior node's index, or a leaf of 1..16 consecutive
// triangles (instances, at the top level), or nothing.
#define VKM_BVH_LEAF        0x80000000u
#define VKM_BVH_EMPTY       0xffffffffu
#define VKM_BVH_COUNT_SHIFT 27u          // bits 27..30: count - 1
#define VKM_BVH_FIRST_MASK  0x07ffffffu  // bits 0..26: the first triangle
#define VKM_BVH_STACK_SIZE  64
// MeshTriangleInfo.material: bit 31 set where the triangle has no vertex normals (flat).
#define VKM_MESH_FLAT       0x80000000u
// MeshInstance.material: the triangles' own materials.
#define VKM_NO_MATERIAL     0xffffffffu

// Light kinds.
#define VKM_LIGHT_POINT       0u
#define VKM_LIGHT_DIRECTIONAL 1u
#define VKM_LIGHT_SPOT        2u
#define VKM_LIGHT_WARN        3u   // rectangular emitter as a grid of point sources
#define VKM_LIGHT_KIND_COUNT  4u

// Material flags.
#define VKM_MATERIAL_BLINN 1u   // specular lobe (N.H)^n instead of Phong's (R.V)^n
#define VKM_MATERIAL_CULL_BACKFACES 2u  // mesh triangles seen from behind are not hit

// Procedural textures and what they drive.
#define VKM_TEXTURE_NONE    0u
#define VKM_TEXTURE_CHECKER 1u
#define VKM_TEXTURE_STRIPES 2u
#define VKM_TEXTURE_NOISE   3u
#define VKM_TEXTURE_IMAGE   4u   // an image file, sampled
#define VKM_TARGET_DIFFUSE  0u   // C = mix(color, texture color, t)
#define VKM_TARGET_SPECULAR 1u   // k_s scaled by t
#define VKM_TARGET_TRANSPARENCY 2u  // k_t scaled by t

// What W(theta) is: the classic constant k_s, or k_s times a Fresnel reflectance.
#define VKM_FRESNEL_NONE       0u
#define VKM_FRESNEL_SCHLICK    1u
#define VKM_FRESNEL_DIELECTRIC 2u
#define VKM_FRESNEL_CONDUCTOR  3u

// Sample patterns in a pixel.
#define VKM_SAMPLER_STRATIFIED 0u  // one jittered sample in each cell of a grid (the default)
#define VKM_SAMPLER_REGULAR    1u  // the cells' centres: POV-Ray's regular supersampling
#define VKM_SAMPLER_SOBOL      2u  // the (0, 2)-sequence of Sobol's first two dimensions, XOR-scrambled per pixel

// Light flags.
#define VKM_LIGHT_CASTS_SHADOWS 1u

// Sentinels.
#define VKM_NO_TRANSFORM 0xffffffffu
// Primitive::shadowLight, and the light a trace is a shadow ray of.
#define VKM_NO_LIGHT       0xffffffffu  // an ordinary occluder
#define VKM_ANY_LIGHT      0xfffffffeu  // casts no shadows: every light's shadow rays pass it
#define VKM_NOT_SHADOW_RAY 0xfffffffdu  // a camera, reflected or refracted ray
#define VKM_NO_HIT       0xffffffffu

// Counters, per dispatch slot (one slot a dispatch keeps every counter far below 2^32). Rays are
// counted per pixel in the accumulator's fourth channel instead: no atomics on the hot path.
#define VKM_COUNTER_NONFINITE    0   // samples that came out NaN and were replaced by 0
#define VKM_COUNTER_CLAMPED      1   // samples or pixel sums beyond what float holds, clamped to float's largest value
#define VKM_COUNTER_SDF_OVERSHOOTS 2 // SDF march steps that crossed a surface unrelaxed: a distance that overestimates
#define VKM_COUNTER_COUNT        3

#endif
