// GPU data layout, std430 (and std140-compatible for SceneHeader), shared by C++ and GLSL.
// Written against three aliases: `real4` (vec4 or dvec4, chosen by the precision build), `f32x4`
// (vec4 in both: mesh data stays float) and `uint`.
// Rules that keep the two languages in step: members are real4 or groups of four uints; no vec3,
// mat3, bool or arrays of scalars. The C++ side checks every size and offset (engine/gpu/layout.cpp).
// This file has no include guard on purpose: C++ includes it once per precision.

// One entry per primitive, sorted by kind; `index` selects the record in that kind's array.
struct Primitive {
  uint kind;         // VKM_PRIM_*
  uint index;        // into the kind's array (Sphere[], Plane[], ...)
  uint material;     // into Material[]
  uint transform;    // into Transform[], or VKM_NO_TRANSFORM when the record is in world space
  uint shadowLight;  // the light whose shape it is (its shadow rays pass), VKM_ANY_LIGHT (it casts
                     // no shadows), or VKM_NO_LIGHT (an ordinary occluder)
  uint pad0;
  uint pad1;
  uint pad2;
};

// Geometry records. A record is in world space, or in object space when its Primitive names a
// transform (the engine folds every similarity into world-space records and keeps the rest).
struct Sphere {
  real4 centerRadius;  // xyz centre, w radius
};
struct Plane {
  real4 normalOffset;  // xyz unit normal n, w offset d: the plane is dot(n, p) = d
  real4 uvOrigin;      // xy: the texture coordinates at the scene's coordinate 0 (world uv of SceneDesc::origin)
};
struct Box {
  real4 boxMin;  // xyz, w unused
  real4 boxMax;  // xyz, w unused
};
struct Disk {
  real4 centerRadius;  // xyz centre, w radius
  real4 normal;        // xyz unit normal, w unused
};
struct Cylinder {      // capped; from `base` along the unit axis for `height`
  real4 baseRadius;    // xyz base centre, w radius
  real4 axisHeight;    // xyz unit axis, w height
};
struct Cone {          // capped frustum: radius w of baseRadius at the base, topRadius.x at the top
  real4 baseRadius;    // xyz base centre, w base radius
  real4 axisHeight;    // xyz unit axis, w height
  real4 topRadius;     // x top radius (0: a pointed cone), yzw unused
};
struct Capsule {       // every point within the radius of the segment from `base` along the axis for `height`
  real4 baseRadius;    // xyz base end of the segment, w radius
  real4 axisHeight;    // xyz unit axis, w the segment's length
};

// Rows of the affine 3x4 matrix objectFromWorld. Normals go back with its transpose.
struct Transform {
  real4 row0;
  real4 row1;
  real4 row2;
};

// The classic model's coefficients (see scenes/README.md for their meaning).
struct Material {
  uint flags;            // VKM_MATERIAL_*
  uint fresnel;          // VKM_FRESNEL_*: what W(theta) is
  uint texture;          // VKM_TEXTURE_*: a procedural pattern t(u, v) in [0, 1]
  uint textureTarget;    // VKM_TARGET_*: what the pattern drives
  uint image;            // image textures: index into the sampler array
  uint trilinear;        // image textures: 1 to blend mip levels by the ray's footprint, 0 for level 0
  uint pad0;
  uint pad1;
  real4 colorAmbient;    // rgb diffuse colour C, w k_a
  real4 specularKs;      // rgb specular colour S, w k_s
  real4 diffuseShine;    // x k_d, y shininess n, z k_r (mirror reflection), w k_t (transparency)
  real4 optics;          // x index of refraction, yzw the unit normal of the one side that emits (0: all)
  real4 fresnelF0;       // rgb F0 of Schlick's approximation
  real4 conductorN;      // rgb real part n of a conductor's complex index of refraction
  real4 conductorK;      // rgb imaginary part k
  real4 absorption;      // rgb Beer-Lambert absorption coefficient per unit length inside
  real4 textureColor;    // rgb the colour where t = 1 (diffuse target), w unused
  real4 textureScale;    // xy pattern cells per unit of u and v, zw offset of (u, v)
  real4 emission;        // rgb E, the radiance the surface adds where a ray sees it; w unused
};

struct Light {
  uint kind;             // VKM_LIGHT_*
  uint flags;            // VKM_LIGHT_CASTS_SHADOWS
  uint gridX;            // Warn: point sources across x and y
  uint gridY;
  real4 position;        // xyz world position (point, spot), w penumbra factor k of soft SDF shadows (0: hard)
  real4 direction;       // xyz unit direction the light travels (directional; spot axis), w unused
  real4 intensity;       // rgb I_l, w unused
  real4 attenuation;     // a0, a1, a2 of 1/(a0 + a1*d + a2*d^2), w unused
  real4 cone;            // spot: x cos(theta_l), y exponent a; Warn: x cos(cut-off), y exponent p,
                         //   z grid points sampled per camera sample (0: all of them); w sin^2 of the
                         //   half-angle (the cone test: precise at tiny angles)
  real4 extentU;         // Warn: xyz half the emitter's width along its own x axis (unit x times size/2)
  real4 extentV;         // Warn: xyz half its height along its own y axis
  real4 flapMin;         // Warn: xyz flap limits in the light's frame (x, y along extentU/V, z the axis)
  real4 flapMax;
};

// Everything one frame needs besides the arrays; a uniform block.
struct SceneHeader {
  real4 cameraOrigin;    // xyz eye position, w unused
  real4 cameraRight;     // xyz right vector scaled by tan(fov/2) * aspect
  real4 cameraUp;        // xyz up vector scaled by tan(fov/2)
  real4 cameraForward;   // xyz unit view direction
  real4 background;      // rgb radiance of rays that hit nothing
  real4 ambient;         // rgb I_a
  real4 quality;         // x minimum contribution of a secondary ray, y pixel spread angle (radians),
                         // z SDF hit threshold relative to t, w SDF maximum march distance
  uint kindCount0;       // records of each analytic kind, by id (primitive_kinds.h): the über
  uint kindCount1;       // shader's counts (VKM_RUNTIME_COUNTS); room for 8 kinds
  uint kindCount2;
  uint kindCount3;
  uint kindCount4;
  uint kindCount5;
  uint kindCount6;
  uint kindCount7;
  uint imageWidth;
  uint imageHeight;
  uint samplesPerPixel;  // total samples of the frame
  uint strataX;          // samples are stratified on a strataX x ceil(spp / strataX) grid
  uint viewWidth;        // multi-view: each view's size; views tile the image row by row
  uint viewHeight;
  uint viewsX;           // views per row
  uint seed;             // decorrelates the sample sequences (0: the historical sequence)
  real4 cutoffs;         // x SDF hit threshold floor (world units), y light cut-off: a point or spot
                         // light whose attenuated intensity (max rgb) is below it is skipped (0: never), zw unused
  // Device addresses (low, high 32 bits) of the mesh arrays, which may exceed maxStorageBufferRange.
  uint meshNodesLo;      // BvhNode[] (BvhWideNode[] with VKM_BVH_WIDE) of every mesh's bottom level
  uint meshNodesHi;
  uint meshTrianglesLo;  // MeshTriangle[] in leaf order
  uint meshTrianglesHi;
  uint meshInfosLo;      // MeshTriangleInfo[] by triangle id
  uint meshInfosHi;
  uint meshVerticesLo;   // MeshVertex[]
  uint meshVerticesHi;
  // Run-time quality knobs: changing one needs no new pipeline (specialization constants only in
  // VKM_CONSTANT_KNOBS builds, kept to measure what run-time values cost).
  uint maxDepth;         // secondary bounces a camera ray may spawn (reflection, refraction)
  uint sdfMaxSteps;      // sphere-tracing steps per ray and SDF object
  uint samplePattern;    // VKM_SAMPLER_*: where a pixel's samples lie
  uint lightCount;       // the über shader's light count (VKM_RUNTIME_COUNTS)
  uint headerPad0;       // to a multiple of 32 bytes (dvec4 alignment in double builds); every
  uint headerPad1;       // other field is read by some shader (ShaderInterface test)
  uint headerPad2;
  uint headerPad3;
};

// One camera of a multi-view render, in the header's camera convention.
struct View {
  real4 origin;          // xyz, w how many views this frame renders (the rest of the grid is idle)
  real4 right;           // scaled by tan(fov/2) * aspect
  real4 up;              // scaled by tan(fov/2)
  real4 forward;
};

// A signed-distance object: its code is generated (generated/scene.glsl); this is its data.
struct SdfObject {
  uint material;
  uint pad0;
  uint pad1;
  uint pad2;
  real4 bound;           // xyz centre, w radius of a sphere holding the surface; w < 0: unbounded.
                         // The centre is the anchor the object's generated code measures from.
  real4 params;          // x step scale (1 for Lipschitz-1 distances, less for ones that overestimate),
                         // y over-relaxation factor omega in [1, 2) (1: plain sphere tracing)
};

// Meshes: a two-level BVH, instances over per-mesh trees, with nodes that hold both children's
// boxes (one node read tests two boxes). Child references: see VKM_BVH_* in constants.h.
struct BvhNode {
  f32x4 leftMin;         // xyz, w the left child's reference (uint bits)
  f32x4 leftMax;         // xyz, w the right child's reference (uint bits)
  f32x4 rightMin;        // xyz, w unused
  f32x4 rightMax;        // xyz, w unused
};
// A 4-wide node (VKM_BVH_WIDE; mesh/bvh_wide.h), one cache line like BvhNode: child i's box on
// axis a is origin[a] + q * 2^(e_a - 127) for its 8-bit q from `lower` and `upper`, rounded
// outward on the host (gpu/wide_node.cpp), so a dequantised box always holds the child.
struct BvhWideNode {
  f32x4 origin;          // xyz the node box's minimum; w (uint bits) byte a: axis a's biased exponent e_a
  f32x4 lower;           // x, y, z (uint bits): byte i is child i's quantised minimum on that axis; w unused
  f32x4 upper;           // x, y, z (uint bits): the maxima; w unused
  f32x4 children;        // the four children's references (uint bits); VKM_BVH_EMPTY past the last
};
struct MeshTriangle {    // object space, in leaf order
  f32x4 v0;              // xyz, w the triangle's id (uint bits) into MeshTriangleInfo[]
  f32x4 v1;
  f32x4 v2;
};
struct MeshTriangleInfo {
  uint v0;               // vertex ids into MeshVertex[]
  uint v1;
  uint v2;
  uint material;         // into Material[]; VKM_MESH_FLAT set: shade with the face normal
};
struct MeshVertex {
  f32x4 positionU;       // xyz object-space position, w texture u
  f32x4 normalV;         // xyz object-space normal (0: none), w texture v
};
struct MeshInstance {
  uint root;             // the mesh's root in the node array
  uint material;         // an override for every triangle, or VKM_NO_MATERIAL
  uint firstTriangle;    // the mesh's first triangle id (ray-query hits: plus the primitive index)
  uint id;               // the instance's index in the scene (hits report it)
  real4 row0;            // rows of objectFromWorld (affine 3x4); normals go back with its transpose
  real4 row1;
  real4 row2;
};

// Push constants of one dispatch: the tile and the sample range it covers.
struct DispatchParams {
  uint tileX;
  uint tileY;
  uint tileWidth;
  uint tileHeight;
  uint sampleBegin;
  uint sampleEnd;
  uint counterSlot;
  uint firstPass;        // 1: overwrite the accumulator, 0: add to it
  // The tile in 8 x 8 pixel blocks, shaded by a (columns x rows) grid of workgroups: workgroup
  // (x, y) shades block x * rows + y. CPU drivers hand each thread a contiguous range of
  // workgroups (lavapipe: rows / threads rows each), so every thread gets blocks from all over
  // the tile instead of one band of it: balanced when a band holds more geometry than another.
  uint blocksX;          // blocks in a row of the tile
  uint blockCount;       // blocks in the tile
  uint rows;             // y extent of the grid (1 on GPUs)
  // VKM_OUTPUT_ADDRESSES builds (images whose per-pixel buffers exceed maxStorageBufferRange):
  // device addresses (low, high 32 bits) of the accumulator, the SDF step counts and the
  // refinement list, instead of their bindings.
  uint outputLo;
  uint outputHi;
  uint sdfStatsLo;
  uint sdfStatsHi;
  uint refineLo;
  uint refineHi;
  uint aovLo;            // and the auxiliary outputs' (VKM_AOVS)
  uint aovHi;
};

// Probe passes (tests): one ray in, its closest hit out.
struct ProbeRay {
  real4 origin;     // xyz
  real4 direction;  // xyz, any length
};
struct ProbeHit {
  uint primitive;   // VKM_NO_HIT for a miss
  uint anyHit;      // traceAny over (0, inf) found something
  uint steps;       // sphere-tracing steps of the closest-hit query (VKM_SDF_STATS builds)
  uint triangle;    // mesh hits: the triangle's id
  real4 normalT;    // xyz unit world normal at the hit, w t
};
