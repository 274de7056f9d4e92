// Mesh ray queries over the two-level BVH: the top level over instances (world space), then each
// instance's bottom level in its object space. Nodes hold both children's boxes; the nearer child
// is visited first, the farther pushed on a small stack; leaves are intersected as soon as their
// box is hit. Shadow rays stop at the first hit. With VKM_MESH_RAYQUERY the same queries go to the
// driver's acceleration structures through GL_EXT_ray_query instead.
#ifndef VKM_MESH_TRAVERSE_GLSL
#define VKM_MESH_TRAVERSE_GLSL
#if VKM_HAS_MESH
#include "buffers.glsl"
#include "triangle.glsl"

#if VKM_MESH_RAYQUERY
#extension GL_EXT_ray_query : require
layout(set = 0, binding = VKM_BINDING_MESH_AS) uniform accelerationStructureEXT meshAccel;
#endif

// Box exit distances are stretched by a few ulps so rounding never culls a box the ray touches
// (Ize 2013): boxes must not leak the rays the watertight test would hit.
#if VKM_DOUBLE
#define VKM_BOX_SLACK R(1.0000000000000004)
#else
#define VKM_BOX_SLACK R(1.0000004)
#endif

// The slabs' t are finite (invDirection has no infinities; coordinates below 1e8), so selects
// stand in for min/max.
bool hitBox(vec3 lo, vec3 hi, WatertightRay r, real tMin, real tMax, out real tEnter) {
  vec3r t0 = vec3r(lo) * r.invDirection - r.originScaled, t1 = vec3r(hi) * r.invDirection - r.originScaled;
  vec3r near = lessOf(t0, t1), far = greaterOf(t0, t1);
  tEnter = greaterOf(greaterOf(near.x, near.y), greaterOf(near.z, tMin));
  return tEnter <= lessOf(lessOf(far.x, far.y), far.z) * VKM_BOX_SLACK && tEnter <= tMax;
}

// The one BVH walk, for both levels: a node holds its two children's boxes; a leaf is visited as
// soon as its box is hit, the nearer inner child is entered first and the farther pushed.
// NODE(i) fetches node i, ROOT is the first, RAY the watertight ray, [TMIN, BEST] the interval
// (BEST shrinks as closer hits are found), VISIT(ref) the code run for a leaf: it may return.
#define VKM_BVH_WALK(NODE, ROOT, RAY, TMIN, BEST, VISIT) \
  { \
    uint stack[VKM_BVH_STACK_SIZE]; \
    uint depth = 0u, node = ROOT; \
    for (;;) { \
      BvhNode n = NODE(node); \
      uint left = floatBitsToUint(n.leftMin.w), right = floatBitsToUint(n.leftMax.w); \
      real tl, tr; \
      bool hitL = hitBox(n.leftMin.xyz, n.leftMax.xyz, RAY, TMIN, BEST, tl); \
      bool hitR = right != VKM_BVH_EMPTY && hitBox(n.rightMin.xyz, n.rightMax.xyz, RAY, TMIN, BEST, tr); \
      if (hitL && (left & VKM_BVH_LEAF) != 0u) { \
        VISIT(left) \
        hitL = false; \
      } \
      if (hitR && (right & VKM_BVH_LEAF) != 0u) { \
        VISIT(right) \
        hitR = false; \
      } \
      if (hitL && hitR) { \
        bool leftFirst = tl <= tr; \
        stack[depth++] = leftFirst ? right : left; \
        node = leftFirst ? left : right; \
      } else if (hitL || hitR) { \
        node = hitL ? left : right; \
      } else { \
        if (depth == 0u) break; \
        node = stack[--depth]; \
      } \
    } \
  }

#include "wide_node.glsl"

#if VKM_BVH_WIDE
// The bottom-level walk over 4-wide nodes (VKM_BVH_WALK's contract): the four boxes are tested
// together; hit leaves are visited at once, then the hit interior children still nearer than
// BEST are sorted by entry distance, the nearest entered and the others pushed farthest first.
#define VKM_BVH_WIDE_WALK(NODE, ROOT, RAY, TMIN, BEST, VISIT) \
  { \
    uint stack[VKM_BVH_STACK_SIZE + 1]; /* + 1: the pushes below store before they count */ \
    uint depth = 0u, node = ROOT; \
    for (;;) { \
      BvhWideNode n = NODE(node); \
      uvec4 refs = floatBitsToUint(n.children); \
      vec4r tEnter; \
      uvec4 hit = uvec4(hitWideBoxes(wideBoxes(n), RAY, TMIN, BEST, tEnter)); \
      uvec4 inner = uvec4(equal(refs & VKM_BVH_LEAF, uvec4(0u))); \
      /* The hit leaves, one bit a child: the loop runs as often as a lane has leaves to visit. */ \
      uvec4 leafHit = hit & (uvec4(1u) - inner) & uvec4(notEqual(refs, uvec4(VKM_BVH_EMPTY))); \
      for (uint leaves = leafHit.x | (leafHit.y << 1u) | (leafHit.z << 2u) | (leafHit.w << 3u); leaves != 0u; \
           leaves &= leaves - 1u) { \
        VISIT(refs[findLSB(leaves)]) \
      } \
      vec4r key = mix(vec4r(VKM_REAL_MAX), tEnter, bvec4(hit & inner & uvec4(lessThanEqual(tEnter, vec4r(BEST))))); \
      wideSort(key, refs); \
      /* Unconditional stores, counted where they are pushes: no masked scatter. */ \
      stack[depth] = refs.w; \
      depth += key.w < VKM_REAL_MAX ? 1u : 0u; \
      stack[depth] = refs.z; \
      depth += key.z < VKM_REAL_MAX ? 1u : 0u; \
      stack[depth] = refs.y; \
      depth += key.y < VKM_REAL_MAX ? 1u : 0u; \
      if (key.x < VKM_REAL_MAX) { \
        node = refs.x; \
      } else { \
        if (depth == 0u) break; \
        node = stack[--depth]; \
      } \
    } \
  }
#endif

#if VKM_HAS_BACKFACE_CULLING
// Whether a triangle seen from behind is not hit: by its instance's material override where the
// instance has one (`instanceMaterial`), else by the triangle's own material.
bool backFaceCulled(uint triangle, uint instanceMaterial) {
  uint m = instanceMaterial != VKM_NO_MATERIAL ? instanceMaterial : VKM_MESH_INFO(triangle).material & ~VKM_MESH_FLAT;
  return (materials[m].flags & VKM_MATERIAL_CULL_BACKFACES) != 0u;
}
#endif

// The closest hit of one leaf's triangles (anyHit: the first); returns true when it found one
// below `best`. `instanceMaterial`: the instance's material override (back-face culling).
bool intersectLeaf(uint ref, WatertightRay r, real tMin, bool anyHit, uint instanceMaterial, inout real best,
                   inout uint triangle, inout vec2r barycentric) {
  uint first = ref & VKM_BVH_FIRST_MASK, count = ((ref >> VKM_BVH_COUNT_SHIFT) & 15u) + 1u;
  bool found = false;
  for (uint i = first; i < first + count; ++i) {
    MeshTriangle tri = VKM_MESH_TRIANGLE(i);
    real t;
    vec2r b;
    bool front;
    if (!intersectTriangle(r, vec3r(tri.v0.xyz), vec3r(tri.v1.xyz), vec3r(tri.v2.xyz), tMin, best, t, b, front)) continue;
    uint id = floatBitsToUint(tri.v0.w);
#if VKM_HAS_BACKFACE_CULLING
    if (!front && backFaceCulled(id, instanceMaterial)) continue;
#endif
    best = t;
    triangle = id;
    barycentric = b;
    found = true;
    if (anyHit) break;
  }
  return found;
}

// One instance's bottom level: the closest hit below `best` (or any, for shadow rays).
bool traverseMesh(uint root, WatertightRay r, real tMin, bool anyHit, uint instanceMaterial, inout real best,
                  inout uint triangle, inout vec2r barycentric) {
  bool found = false;
#define VKM_TRIANGLE_LEAF(ref) \
  found = intersectLeaf(ref, r, tMin, anyHit, instanceMaterial, best, triangle, barycentric) || found; \
  if (found && anyHit) return true;
#if VKM_BVH_WIDE
  VKM_BVH_WIDE_WALK(VKM_MESH_WIDE_NODE, root, r, tMin, best, VKM_TRIANGLE_LEAF)
#else
  VKM_BVH_WALK(VKM_MESH_NODE, root, r, tMin, best, VKM_TRIANGLE_LEAF)
#endif
#undef VKM_TRIANGLE_LEAF
  return found;
}

// One instance's triangles in its object space; on a closer hit below hit.t, takes it (the
// material stays the instance's override, VKM_NO_MATERIAL without one: resolveMeshMaterial).
bool traceInstance(uint k, Ray ray, real tMin, bool anyHit, inout Hit hit) {
  MeshInstance inst = meshInstances[k];
  WatertightRay local = watertightRay(instancePoint(inst, ray.origin), instanceVector(inst, ray.direction));
  uint triangle = 0u;
  vec2r barycentric = vec2r(0);
  if (!traverseMesh(inst.root, local, tMin, anyHit, inst.material, hit.t, triangle, barycentric)) return false;
  hit.primitive = meshPrimitiveBase() + inst.id;
  hit.triangle = triangle;
  hit.barycentric = barycentric;
  hit.material = inst.material;
  return true;
}

// The material of the closest triangle, once: the instance's override or the triangle's own.
void resolveMeshMaterial(inout Hit hit) {
  if (hit.material == VKM_NO_MATERIAL) hit.material = VKM_MESH_INFO(hit.triangle).material & ~VKM_MESH_FLAT;
}

// Closest hit among the instances' triangles below hit.t; updates hit. anyHit: stop at the first.
bool traceMeshesOf(Ray ray, real tMin, bool anyHit, inout Hit hit) {
#if VKM_MESH_RAYQUERY
  rayQueryEXT q;
#if VKM_HAS_BACKFACE_CULLING
  // Every triangle a candidate (no opaque fast path), so the material decides: a back face of a
  // culling material is not committed. The facing is the BVH backend's (counter-clockwise side
  // towards the ray), from the triangle in object space, whatever the driver's winding rule.
  uint flags = gl_RayFlagsNoOpaqueEXT | (anyHit ? gl_RayFlagsTerminateOnFirstHitEXT : 0u);
  rayQueryInitializeEXT(q, meshAccel, flags, 0xffu, vec3(ray.origin), float(tMin), vec3(ray.direction), float(hit.t));
  while (rayQueryProceedEXT(q)) {
    if (rayQueryGetIntersectionTypeEXT(q, false) != gl_RayQueryCandidateIntersectionTriangleEXT) continue;
    MeshInstance candidate = meshInstances[uint(rayQueryGetIntersectionInstanceCustomIndexEXT(q, false))];
    uint triangle = candidate.firstTriangle + uint(rayQueryGetIntersectionPrimitiveIndexEXT(q, false));
    MeshTriangleInfo info = VKM_MESH_INFO(triangle);
    vec3 a = VKM_MESH_VERTEX(info.v0).positionU.xyz, b = VKM_MESH_VERTEX(info.v1).positionU.xyz,
         c = VKM_MESH_VERTEX(info.v2).positionU.xyz;
    bool front = dot(cross(b - a, c - a), rayQueryGetIntersectionObjectRayDirectionEXT(q, false)) < 0.0;
    if (front || !backFaceCulled(triangle, candidate.material)) rayQueryConfirmIntersectionEXT(q);
  }
#else
  uint flags = gl_RayFlagsOpaqueEXT | (anyHit ? gl_RayFlagsTerminateOnFirstHitEXT : 0u);
  rayQueryInitializeEXT(q, meshAccel, flags, 0xffu, vec3(ray.origin), float(tMin), vec3(ray.direction), float(hit.t));
  while (rayQueryProceedEXT(q)) {
  }
#endif
  if (rayQueryGetIntersectionTypeEXT(q, true) != gl_RayQueryCommittedIntersectionTriangleEXT) return false;
  uint id = uint(rayQueryGetIntersectionInstanceCustomIndexEXT(q, true));
  MeshInstance inst = meshInstances[id];
  hit.t = real(rayQueryGetIntersectionTEXT(q, true));
  hit.primitive = meshPrimitiveBase() + id;
  // Geometry 0 of the mesh's BLAS: the primitive index is the triangle's index in its mesh.
  hit.triangle = inst.firstTriangle + uint(rayQueryGetIntersectionPrimitiveIndexEXT(q, true));
  hit.barycentric = vec2r(rayQueryGetIntersectionBarycentricsEXT(q, true));
  hit.material = inst.material;
  resolveMeshMaterial(hit);
  return true;
#else
#if VKM_MESH_ONE_INSTANCE  // no top level to walk (12% faster here)
  if (!traceInstance(0u, ray, tMin, anyHit, hit)) return false;
  resolveMeshMaterial(hit);
  return true;
#else
  WatertightRay world = watertightRay(ray.origin, ray.direction);
  bool found = false;
  // A top-level leaf lists instances: each one's bottom level, in its object space.
#define VKM_TLAS_NODE(i) tlasNodes[i]
#define VKM_INSTANCE_LEAF(ref) \
  for (uint k = (ref) & VKM_BVH_FIRST_MASK, kEnd = k + (((ref) >> VKM_BVH_COUNT_SHIFT) & 15u) + 1u; k < kEnd; ++k) { \
    if (!traceInstance(k, ray, tMin, anyHit, hit)) continue; \
    found = true; \
    if (anyHit) return true; \
  }
  VKM_BVH_WALK(VKM_TLAS_NODE, 0u, world, tMin, hit.t, VKM_INSTANCE_LEAF)
#undef VKM_INSTANCE_LEAF
#undef VKM_TLAS_NODE
  if (found) resolveMeshMaterial(hit);
  return found;
#endif
#endif
}

#endif
#endif
