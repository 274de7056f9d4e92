// Packet traversal of a scene's mesh instances (VKM_MESH_PACKETS): the 8 lanes of a subgroup walk
// the BVHs together for VKM_PACKET_RAYS rays a lane, in uniform control flow. A node is
// visited when any of the packet's rays hits its box, so the node's cost (one texel fetch by
// lanes 0-3, broadcasts, votes, the stack) is shared by 8 x VKM_PACKET_RAYS coherent rays; on
// lavapipe, where a node visit costs the same for 1 lane or 8, that is what makes traversal fast
// (1M-triangle benchmark: see tests/bench/minimal_mesh_packet.comp). Per ray, the box and
// triangle tests are the per-ray traversal's own (hitBox, the watertight intersectTriangle), so a
// packet finds the same hits.
//
// Contract: every lane of the subgroup calls together (uniform control flow), the subgroup has 8
// lanes, and the BVH is read as texels (VKM_MESH_TEXELS); float precision only.
#ifndef VKM_MESH_PACKET_GLSL
#define VKM_MESH_PACKET_GLSL
#if VKM_MESH_PACKETS
#if VKM_DOUBLE || !VKM_MESH_TEXELS
#error "VKM_MESH_PACKETS needs float precision and VKM_MESH_TEXELS"
#endif
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_EXT_control_flow_attributes : require  // [[unroll]]: the per-ray arrays stay in registers
#include "traverse.glsl"

#define VKM_LANE(v, i) subgroupBroadcast(v, i)

// True when `b` holds on some lane. ORs of broadcasts: llvmpipe's subgroupAny is a loop with a
// branch per lane, this is eight permutes.
bool packetAnyLane(bool b) {
  uint x = b ? 1u : 0u;
  return ((VKM_LANE(x, 0) | VKM_LANE(x, 1)) | (VKM_LANE(x, 2) | VKM_LANE(x, 3)) |
          (VKM_LANE(x, 4) | VKM_LANE(x, 5)) | (VKM_LANE(x, 6) | VKM_LANE(x, 7))) != 0u;
}

// The packet's traversal stack, spread over the lanes: entry k lives in lane k % 8 of register
// k / 8 (64 entries, VKM_BVH_STACK_SIZE), so a push and a pop are selects and one shuffle.
struct PacketStack {
  uint r0, r1, r2, r3, r4, r5, r6, r7;
  uint depth;
};

void packetPush(inout PacketStack s, uint ref) {
  uint reg = s.depth >> 3u;
  bool mine = gl_SubgroupInvocationID == (s.depth & 7u);
  s.r0 = mine && reg == 0u ? ref : s.r0;
  s.r1 = mine && reg == 1u ? ref : s.r1;
  s.r2 = mine && reg == 2u ? ref : s.r2;
  s.r3 = mine && reg == 3u ? ref : s.r3;
  s.r4 = mine && reg == 4u ? ref : s.r4;
  s.r5 = mine && reg == 5u ? ref : s.r5;
  s.r6 = mine && reg == 6u ? ref : s.r6;
  s.r7 = mine && reg == 7u ? ref : s.r7;
  ++s.depth;
}

uint packetPop(inout PacketStack s) {
  --s.depth;
  uint reg = s.depth >> 3u;
  uint held = reg < 4u ? (reg < 2u ? (reg == 0u ? s.r0 : s.r1) : (reg == 2u ? s.r2 : s.r3))
                       : (reg < 6u ? (reg == 4u ? s.r4 : s.r5) : (reg == 6u ? s.r6 : s.r7));
  return subgroupShuffle(held, s.depth & 7u);
}

// True when no ray of the packet is still open (best[k] <= tMin on every lane).
bool packetDone(real best[VKM_PACKET_RAYS], real tMin) {
  bool open = false;
  [[unroll]] for (int k = 0; k < VKM_PACKET_RAYS; ++k) open = open || best[k] > tMin;
  return !packetAnyLane(open);
}

// After a node: the nearer of two hit children (ordered along `order`; `leftMinusRight`: the left
// box's centre minus the right's, doubled; the farther is pushed), the one hit child, or the top
// of the stack; false when the walk is done.
bool packetNext(bool anyL, bool anyR, uint left, uint right, vec3 leftMinusRight, vec3 order,
                inout PacketStack stack, inout uint node) {
  if (anyL && anyR) {
    bool leftFirst = dot(leftMinusRight, order) <= 0.0;
    packetPush(stack, leftFirst ? right : left);
    node = leftFirst ? left : right;
  } else if (anyL || anyR) {
    node = anyL ? left : right;
  } else {
    if (stack.depth == 0u) return false;
    node = packetPop(stack);
  }
  return true;
}

// The packet's rays against the triangles of leaf `ref` (lane j < 3 fetches vertex j of each),
// for tracePacketInstance.
void intersectPacketLeaf(uint ref, WatertightRay local[VKM_PACKET_RAYS], uint instanceMaterial, uint index, int texel,
                         real tMin, bool anyHit, inout real best[VKM_PACKET_RAYS], inout bool found[VKM_PACKET_RAYS],
                         inout uint instance[VKM_PACKET_RAYS], inout uint triangle[VKM_PACKET_RAYS],
                         inout vec2r barycentric[VKM_PACKET_RAYS]) {
  uint first = ref & VKM_BVH_FIRST_MASK, count = ((ref >> VKM_BVH_COUNT_SHIFT) & 15u) + 1u;
  for (uint i = first; i < first + count; ++i) {
    // Lane j < 3 fetches vertex j (v0.w: the triangle's id).
    vec4 t = texelFetch(meshTriangleTexels, int(i) * 3 + min(texel, 2));
    vec3 v0 = vec3(VKM_LANE(t.x, 0), VKM_LANE(t.y, 0), VKM_LANE(t.z, 0));
    vec3 v1 = vec3(VKM_LANE(t.x, 1), VKM_LANE(t.y, 1), VKM_LANE(t.z, 1));
    vec3 v2 = vec3(VKM_LANE(t.x, 2), VKM_LANE(t.y, 2), VKM_LANE(t.z, 2));
    uint id = floatBitsToUint(VKM_LANE(t.w, 0));
#if VKM_HAS_BACKFACE_CULLING
    bool cullBack = backFaceCulled(id, instanceMaterial);
#endif
    [[unroll]] for (int k = 0; k < VKM_PACKET_RAYS; ++k) {
      real tHit;
      vec2r b;
      bool front;
      bool hit = best[k] > tMin && intersectTriangle(local[k], v0, v1, v2, tMin, best[k], tHit, b, front);
#if VKM_HAS_BACKFACE_CULLING
      hit = hit && (front || !cullBack);
#endif
      if (hit) {
        best[k] = anyHit ? R(-1.0) : tHit;  // a shadow ray is done: it drops out
        found[k] = true;
        instance[k] = index;
        triangle[k] = id;
        barycentric[k] = b;
      }
    }
  }
}

#if VKM_BVH_WIDE
// The packet's OR over lanes of a 4-bit child mask.
uint packetAnyLaneBits(uint bits) {
  return (VKM_LANE(bits, 0) | VKM_LANE(bits, 1)) | (VKM_LANE(bits, 2) | VKM_LANE(bits, 3)) |
         (VKM_LANE(bits, 4) | VKM_LANE(bits, 5)) | (VKM_LANE(bits, 6) | VKM_LANE(bits, 7));
}

// The bottom-level walk over 4-wide nodes for the packet (tracePacketInstance): a child is
// visited when some ray of the packet hits its box; hit leaves at once, then the hit interior
// children in their order along `order` (box centres), the nearest entered, the rest pushed.
void walkPacketBvh(uint root, bool walking, WatertightRay local[VKM_PACKET_RAYS], vec3 order, uint instanceMaterial,
                   uint index, real tMin, bool anyHit, inout real best[VKM_PACKET_RAYS],
                   inout bool found[VKM_PACKET_RAYS], inout uint instance[VKM_PACKET_RAYS],
                   inout uint triangle[VKM_PACKET_RAYS], inout vec2r barycentric[VKM_PACKET_RAYS]) {
  int texel = int(gl_SubgroupInvocationID & 3u);
  PacketStack stack = PacketStack(0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u);
  uint node = root;
  while (walking) {
    // Lane j < 4 fetches the node's texel j (origin | exponents, lower, upper, children).
    vec4 q = texelFetch(meshNodeTexels, int(node) * 4 + texel);
    BvhWideNode n = BvhWideNode(vec4(VKM_LANE(q.x, 0), VKM_LANE(q.y, 0), VKM_LANE(q.z, 0), VKM_LANE(q.w, 0)),
                                vec4(VKM_LANE(q.x, 1), VKM_LANE(q.y, 1), VKM_LANE(q.z, 1), 0.0),
                                vec4(VKM_LANE(q.x, 2), VKM_LANE(q.y, 2), VKM_LANE(q.z, 2), 0.0),
                                vec4(VKM_LANE(q.x, 3), VKM_LANE(q.y, 3), VKM_LANE(q.z, 3), VKM_LANE(q.w, 3)));
    WideBoxes boxes = wideBoxes(n);
    uvec4 refs = floatBitsToUint(n.children);
    uint hits = 0u;  // bit c: a ray of this lane enters child c
    [[unroll]] for (int k = 0; k < VKM_PACKET_RAYS; ++k) {
      vec4r tEnter;
      uvec4 h = uvec4(hitWideBoxes(boxes, local[k], tMin, best[k], tEnter));
      hits |= h.x | (h.y << 1u) | (h.z << 2u) | (h.w << 3u);
    }
    hits = packetAnyLaneBits(hits);
    for (int c = 0; c < 4; ++c) {
      if ((hits & (1u << c)) == 0u || refs[c] == VKM_BVH_EMPTY || (refs[c] & VKM_BVH_LEAF) == 0u) continue;
      intersectPacketLeaf(refs[c], local, instanceMaterial, index, texel, tMin, anyHit, best, found, instance,
                          triangle, barycentric);
      if (anyHit && packetDone(best, tMin)) return;
    }
    uvec4 entered = (uvec4(hits) >> uvec4(0u, 1u, 2u, 3u)) & uvec4(equal(refs & VKM_BVH_LEAF, uvec4(0u)));
    vec4 along = (boxes.loX + boxes.hiX) * order.x + (boxes.loY + boxes.hiY) * order.y + (boxes.loZ + boxes.hiZ) * order.z;
    vec4r key = mix(vec4r(VKM_REAL_MAX), vec4r(along), bvec4(entered & 1u));
    wideSort(key, refs);
    if (key.w < VKM_REAL_MAX) packetPush(stack, refs.w);
    if (key.z < VKM_REAL_MAX) packetPush(stack, refs.z);
    if (key.y < VKM_REAL_MAX) packetPush(stack, refs.y);
    if (key.x < VKM_REAL_MAX) {
      node = refs.x;
    } else {
      if (stack.depth == 0u) break;
      node = packetPop(stack);
    }
  }
}
#else
// The bottom-level walk over binary nodes for the packet (tracePacketInstance): a child is
// visited when some ray of the packet hits its box; the nearer along `order` first.
void walkPacketBvh(uint root, bool walking, WatertightRay local[VKM_PACKET_RAYS], vec3 order, uint instanceMaterial,
                   uint index, real tMin, bool anyHit, inout real best[VKM_PACKET_RAYS],
                   inout bool found[VKM_PACKET_RAYS], inout uint instance[VKM_PACKET_RAYS],
                   inout uint triangle[VKM_PACKET_RAYS], inout vec2r barycentric[VKM_PACKET_RAYS]) {
  int texel = int(gl_SubgroupInvocationID & 3u);
  PacketStack stack = PacketStack(0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u);
  uint node = root;
  while (walking) {
    // Lane j < 4 fetches the node's texel j (left min | left ref, left max | right ref, right min, right max).
    vec4 q = texelFetch(meshNodeTexels, int(node) * 4 + texel);
    vec3 leftMin = vec3(VKM_LANE(q.x, 0), VKM_LANE(q.y, 0), VKM_LANE(q.z, 0));
    vec3 leftMax = vec3(VKM_LANE(q.x, 1), VKM_LANE(q.y, 1), VKM_LANE(q.z, 1));
    vec3 rightMin = vec3(VKM_LANE(q.x, 2), VKM_LANE(q.y, 2), VKM_LANE(q.z, 2));
    vec3 rightMax = vec3(VKM_LANE(q.x, 3), VKM_LANE(q.y, 3), VKM_LANE(q.z, 3));
    uint left = floatBitsToUint(VKM_LANE(q.w, 0)), right = floatBitsToUint(VKM_LANE(q.w, 1));
    bool hitL = false, hitR = false;
    [[unroll]] for (int k = 0; k < VKM_PACKET_RAYS; ++k) {
      real tEnter;
      hitL = hitBox(leftMin, leftMax, local[k], tMin, best[k], tEnter) || hitL;
      hitR = hitBox(rightMin, rightMax, local[k], tMin, best[k], tEnter) || hitR;
    }
    bool anyL = packetAnyLane(hitL), anyR = right != VKM_BVH_EMPTY && packetAnyLane(hitR);
    for (int side = 0; side < 2; ++side) {
      uint ref = side == 0 ? left : right;
      if (!(side == 0 ? anyL : anyR) || (ref & VKM_BVH_LEAF) == 0u) continue;
      if (side == 0) anyL = false; else anyR = false;
      intersectPacketLeaf(ref, local, instanceMaterial, index, texel, tMin, anyHit, best, found, instance, triangle,
                          barycentric);
      if (anyHit && packetDone(best, tMin)) return;
    }
    if (!packetNext(anyL, anyR, left, right, leftMin + leftMax - rightMin - rightMax, order, stack, node)) break;
  }
}
#endif

// The packet's rays against one instance's triangles (the instance `index`): ray k takes part
// when best[k] > tMin, and on a hit below best[k] takes it (anyHit: takes the first, then drops
// out), noting found[k], instance[k], triangle[k] and barycentric[k].
void tracePacketInstance(MeshInstance inst, uint index, Ray rays[VKM_PACKET_RAYS], real tMin, bool anyHit,
                         inout real best[VKM_PACKET_RAYS], inout bool found[VKM_PACKET_RAYS],
                         inout uint instance[VKM_PACKET_RAYS], inout uint triangle[VKM_PACKET_RAYS],
                         inout vec2r barycentric[VKM_PACKET_RAYS]) {
  WatertightRay local[VKM_PACKET_RAYS];
  bool live = false;
  [[unroll]] for (int k = 0; k < VKM_PACKET_RAYS; ++k) {
    local[k] = watertightRay(instancePoint(inst, rays[k].origin), instanceVector(inst, rays[k].direction));
    live = live || best[k] > tMin;
  }
  // Children are ordered along the first ray of lane 0.
  vec3 order = vec3(VKM_LANE(local[0].direction.x, 0), VKM_LANE(local[0].direction.y, 0),
                    VKM_LANE(local[0].direction.z, 0));
  // The walk is a loop on `walking`, not an `if` around an endless loop: llvmpipe runs both
  // sides of every `if` under a mask, but skips a loop whose condition holds on no lane, so a
  // packet with no live ray costs one vote.
  walkPacketBvh(inst.root, packetAnyLane(live), local, order, inst.material, index, tMin, anyHit, best, found,
                instance, triangle, barycentric);
}

// The mesh instance array as floats, for lane-distributed loads of top-level nodes (16 floats).
layout(std430, set = 0, binding = VKM_BINDING_MESH_TLAS) readonly buffer MeshTlasFloats { float tlasFloats[]; };

// The packet's rays against every mesh instance (see tracePacketInstance): the one instance
// directly (VKM_MESH_ONE_INSTANCE), else the top-level BVH walked as a packet too, each instance
// leaf traced in its object space.
void tracePacket(Ray rays[VKM_PACKET_RAYS], real tMin, bool anyHit, inout real best[VKM_PACKET_RAYS],
                 out bool found[VKM_PACKET_RAYS], out uint instance[VKM_PACKET_RAYS],
                 out uint triangle[VKM_PACKET_RAYS], out vec2r barycentric[VKM_PACKET_RAYS]) {
  bool live = false;
  [[unroll]] for (int k = 0; k < VKM_PACKET_RAYS; ++k) {
    found[k] = false;
    instance[k] = 0u;
    triangle[k] = 0u;
    barycentric[k] = vec2r(0);
    live = live || best[k] > tMin;
  }
#if VKM_MESH_ONE_INSTANCE
  // One instance, at a constant index (one load for the subgroup, not one a lane); no top level.
  tracePacketInstance(meshInstances[0], 0u, rays, tMin, anyHit, best, found, instance, triangle, barycentric);
#else
  // Only what the box test reads stays live across the bottom-level walks (register pressure).
  vec3r invDirection[VKM_PACKET_RAYS], originScaled[VKM_PACKET_RAYS];
  [[unroll]] for (int k = 0; k < VKM_PACKET_RAYS; ++k) {
    WatertightRay w = watertightRay(rays[k].origin, rays[k].direction);
    invDirection[k] = w.invDirection;
    originScaled[k] = w.originScaled;
  }
  vec3 order = vec3(VKM_LANE(rays[0].direction.x, 0), VKM_LANE(rays[0].direction.y, 0),
                    VKM_LANE(rays[0].direction.z, 0));
  uint lane = gl_SubgroupInvocationID;
  PacketStack stack = PacketStack(0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u);
  uint node = 0u;
  bool walking = packetAnyLane(live);
  while (walking) {
    // Lane j fetches floats j and 8 + j of the node (BvhNode: left min | ref, left max | ref, right min, right max).
    float a = tlasFloats[node * 16u + lane], b = tlasFloats[node * 16u + 8u + lane];
    vec3 leftMin = vec3(VKM_LANE(a, 0), VKM_LANE(a, 1), VKM_LANE(a, 2));
    vec3 leftMax = vec3(VKM_LANE(a, 4), VKM_LANE(a, 5), VKM_LANE(a, 6));
    vec3 rightMin = vec3(VKM_LANE(b, 0), VKM_LANE(b, 1), VKM_LANE(b, 2));
    vec3 rightMax = vec3(VKM_LANE(b, 4), VKM_LANE(b, 5), VKM_LANE(b, 6));
    uint left = floatBitsToUint(VKM_LANE(a, 3)), right = floatBitsToUint(VKM_LANE(a, 7));
    bool hitL = false, hitR = false;
    [[unroll]] for (int k = 0; k < VKM_PACKET_RAYS; ++k) {
      WatertightRay w;
      w.invDirection = invDirection[k];
      w.originScaled = originScaled[k];
      real tEnter;
      hitL = hitBox(leftMin, leftMax, w, tMin, best[k], tEnter) || hitL;
      hitR = hitBox(rightMin, rightMax, w, tMin, best[k], tEnter) || hitR;
    }
    bool anyL = packetAnyLane(hitL), anyR = right != VKM_BVH_EMPTY && packetAnyLane(hitR);
    for (int side = 0; side < 2; ++side) {
      uint ref = side == 0 ? left : right;
      if (!(side == 0 ? anyL : anyR) || (ref & VKM_BVH_LEAF) == 0u) continue;
      if (side == 0) anyL = false; else anyR = false;
      uint first = ref & VKM_BVH_FIRST_MASK, count = ((ref >> VKM_BVH_COUNT_SHIFT) & 15u) + 1u;
      for (uint i = first; i < first + count; ++i)
        tracePacketInstance(meshInstances[i], i, rays, tMin, anyHit, best, found, instance, triangle, barycentric);
      if (anyHit && packetDone(best, tMin)) return;
    }
    if (!packetNext(anyL, anyR, left, right, leftMin + leftMax - rightMin - rightMax, order, stack, node)) break;
  }
#endif
}

#endif
#endif
