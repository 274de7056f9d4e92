// 4-wide BVH nodes (VKM_BVH_WIDE, BvhWideNode): the four children's boxes, quantised to 8 bits an
// axis against the node's box, decoded once a node and tested together, one child a vector lane.
// Decoding is exact: q * 2^e is exact and origin + q * 2^e rounds once, as on the host
// (engine/gpu/wide_node.cpp), which rounded every box outward, so a child's decoded box holds it.
#ifndef VKM_MESH_WIDE_NODE_GLSL
#define VKM_MESH_WIDE_NODE_GLSL
#if VKM_HAS_MESH && VKM_BVH_WIDE

// A node's children's boxes, one child a component.
struct WideBoxes {
  vec4 loX, loY, loZ, hiX, hiY, hiZ;
};

vec4 wideDequantise(float origin, uint exponents, uint axis, uint bytes) {
  float step = uintBitsToFloat(((exponents >> (8u * axis)) & 255u) << 23u);  // 2^(e - 127)
  return origin + vec4(uvec4(bytes, bytes >> 8u, bytes >> 16u, bytes >> 24u) & 255u) * step;
}

WideBoxes wideBoxes(BvhWideNode n) {
  uint e = floatBitsToUint(n.origin.w);
  uvec4 lo = floatBitsToUint(n.lower), hi = floatBitsToUint(n.upper);
  return WideBoxes(wideDequantise(n.origin.x, e, 0u, lo.x), wideDequantise(n.origin.y, e, 1u, lo.y),
                   wideDequantise(n.origin.z, e, 2u, lo.z), wideDequantise(n.origin.x, e, 0u, hi.x),
                   wideDequantise(n.origin.y, e, 1u, hi.y), wideDequantise(n.origin.z, e, 2u, hi.z));
}

// Which of the four boxes the ray enters within [tMin, tMax], and where (hitBox's slab test and
// slack, a child a component). Children past the node's last are not masked here.
bvec4 hitWideBoxes(WideBoxes b, WatertightRay r, real tMin, real tMax, out vec4r tEnter) {
  vec4r x0 = vec4r(b.loX) * r.invDirection.x - r.originScaled.x, x1 = vec4r(b.hiX) * r.invDirection.x - r.originScaled.x;
  vec4r y0 = vec4r(b.loY) * r.invDirection.y - r.originScaled.y, y1 = vec4r(b.hiY) * r.invDirection.y - r.originScaled.y;
  vec4r z0 = vec4r(b.loZ) * r.invDirection.z - r.originScaled.z, z1 = vec4r(b.hiZ) * r.invDirection.z - r.originScaled.z;
  tEnter = greaterOf(greaterOf(lessOf(x0, x1), lessOf(y0, y1)), greaterOf(lessOf(z0, z1), vec4r(tMin)));
  vec4r tExit = lessOf(lessOf(greaterOf(x0, x1), greaterOf(y0, y1)), greaterOf(z0, z1)) * VKM_BOX_SLACK;
  return lessThanEqual(tEnter, lessOf(tExit, vec4r(tMax)));
}

// One compare-exchange of a sorting network: (ka, ra) and (kb, rb) in ascending key order.
void wideOrderPair(inout real ka, inout uint ra, inout real kb, inout uint rb) {
  bool swap = kb < ka;
  real k = swap ? kb : ka;
  kb = swap ? ka : kb;
  ka = k;
  uint r = swap ? rb : ra;
  rb = swap ? ra : rb;
  ra = r;
}

// Four (key, reference) pairs sorted by key, ascending (five compare-exchanges).
void wideSort(inout vec4r key, inout uvec4 ref) {
  real k0 = key.x, k1 = key.y, k2 = key.z, k3 = key.w;
  uint r0 = ref.x, r1 = ref.y, r2 = ref.z, r3 = ref.w;
  wideOrderPair(k0, r0, k1, r1);
  wideOrderPair(k2, r2, k3, r3);
  wideOrderPair(k0, r0, k2, r2);
  wideOrderPair(k1, r1, k3, r3);
  wideOrderPair(k1, r1, k2, r2);
  key = vec4r(k0, k1, k2, k3);
  ref = uvec4(r0, r1, r2, r3);
}

#endif
#endif
