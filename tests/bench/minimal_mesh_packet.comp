// The packet counterpart of minimal_mesh_texels.comp, for `bench_mesh_minimal`: a subgroup of 8
// lanes walks the tree together for an 8 x RAYS block of pixels (lane = column, RAYS rays a lane),
// in uniform control flow: a node is visited when any of the packet's rays hits its box, so its
// cost (one texel fetch by lanes 0-3, broadcasts, votes, the stack) is shared by 8 RAYS rays.
// Any-lane votes are ORs of broadcasts (llvmpipe's subgroupAny is a loop over the lanes); the
// stack lives in registers across the lanes (entry k in lane k % 8 of register k / 8); children
// are ordered along the packet's first ray. Needs every lane of the subgroup (8 on lavapipe)
// active, which this shader guarantees: rays without a pixel ride along disabled.
// Measured (1M-triangle knot, 1080p): RAYS 1: 420 ms, 2: 280, 4: 222, 8: 202 (minimal_mesh_texels 459).
#version 460
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_EXT_samplerless_texture_functions : require
#define RAYS 8
layout(local_size_x = 8, local_size_y = 1) in;

layout(std430, binding = 0) writeonly buffer Image { vec4 pixels[]; };
layout(binding = 4) uniform textureBuffer nodeTexels;      // 4 RGBA32F texels a node
layout(binding = 5) uniform textureBuffer triangleTexels;  // 3 a triangle
layout(std140, binding = 3) uniform Params {
  vec4 eye;       // xyz, w root
  vec4 right;
  vec4 up;
  vec4 forward;
  vec4 toLight;   // xyz unit
  vec4 color;     // rgb diffuse colour, w k_a
  vec4 light;     // rgb intensity, w k_d
  vec4 ambient;
  vec4 background;
  uvec4 size;
} p;

const uint LEAF = 0x80000000u, EMPTY = 0xffffffffu;

#define BC(v, i) subgroupBroadcast(v, i)

// Every lane takes part (uniform control flow), so lane k's value is live for each broadcast.
bool anyLane(bool b) {
  uint x = b ? 1u : 0u;
  return ((BC(x, 0) | BC(x, 1)) | (BC(x, 2) | BC(x, 3)) | (BC(x, 4) | BC(x, 5)) | (BC(x, 6) | BC(x, 7))) != 0u;
}

float lo2(float a, float b) { return a < b ? a : b; }
float hi2(float a, float b) { return a > b ? a : b; }
vec3 lo3(vec3 a, vec3 b) { return mix(b, a, lessThan(a, b)); }
vec3 hi3(vec3 a, vec3 b) { return mix(b, a, greaterThan(a, b)); }
bool box(vec3 lo, vec3 hi, vec3 o, vec3 inv, float tMax, out float tNear) {
  vec3 a = (lo - o) * inv, b = (hi - o) * inv;
  vec3 n = lo3(a, b), f = hi3(a, b);
  tNear = hi2(hi2(n.x, n.y), hi2(n.z, 0.0));
  return tNear <= lo2(lo2(f.x, f.y), lo2(f.z, tMax));
}


// RAYS rays a lane: the subgroup's 8 lanes hold an 8 x RAYS block of pixels (lane = column).
struct Rays { vec3 o[RAYS]; vec3 d[RAYS]; vec3 inv[RAYS]; float best[RAYS]; vec3 n[RAYS]; };

void traceN(inout Rays R, bool anyHit) {
  uint lane = gl_SubgroupInvocationID;
  vec3 dPacket = vec3(BC(R.d[0].x, 0), BC(R.d[0].y, 0), BC(R.d[0].z, 0));
  bool any0 = false;
  for (int k = 0; k < RAYS; ++k) { R.inv[k] = 1.0 / R.d[k]; any0 = any0 || R.best[k] > 0.0; R.n[k] = vec3(0); }
  uint s0 = 0u, s1 = 0u, s2 = 0u, s3 = 0u, s4 = 0u, s5 = 0u, s6 = 0u, s7 = 0u;
  uint depth = 0u, node = floatBitsToUint(p.eye.w);
  if (!anyLane(any0)) return;
  for (;;) {
    vec4 q = texelFetch(nodeTexels, int(node * 4u + (lane & 3u)));
    vec3 lmin = vec3(BC(q.x, 0), BC(q.y, 0), BC(q.z, 0)), lmax = vec3(BC(q.x, 1), BC(q.y, 1), BC(q.z, 1));
    vec3 rmin = vec3(BC(q.x, 2), BC(q.y, 2), BC(q.z, 2)), rmax = vec3(BC(q.x, 3), BC(q.y, 3), BC(q.z, 3));
    uint l = floatBitsToUint(BC(q.w, 0)), r = floatBitsToUint(BC(q.w, 1));
    float t;
    bool hl = false, hr = false;
    for (int k = 0; k < RAYS; ++k) {
      hl = hl || box(lmin, lmax, R.o[k], R.inv[k], R.best[k], t);
      hr = hr || box(rmin, rmax, R.o[k], R.inv[k], R.best[k], t);
    }
    hr = hr && r != EMPTY;
    bool anyL = anyLane(hl), anyR = anyLane(hr);
    for (int side = 0; side < 2; ++side) {
      uint ref = side == 0 ? l : r;
      if (!(side == 0 ? anyL : anyR) || (ref & LEAF) == 0u) continue;
      uint first = ref & 0x07ffffffu, count = ((ref >> 27) & 15u) + 1u;
      for (uint i = first; i < first + count; ++i) {
        vec4 tq = texelFetch(triangleTexels, int(i * 3u + min(lane, 2u)));
        vec3 v0 = vec3(BC(tq.x, 0), BC(tq.y, 0), BC(tq.z, 0)), v1 = vec3(BC(tq.x, 1), BC(tq.y, 1), BC(tq.z, 1));
        vec3 v2 = vec3(BC(tq.x, 2), BC(tq.y, 2), BC(tq.z, 2));
        vec3 e1 = v1 - v0, e2 = v2 - v0;
        for (int k = 0; k < RAYS; ++k) {
          vec3 qq = cross(R.d[k], e2);
          float det = dot(e1, qq);
          float f = 1.0 / det;
          vec3 s = R.o[k] - v0;
          float u = f * dot(s, qq);
          vec3 kk = cross(s, e1);
          float v = f * dot(R.d[k], kk), dist = f * dot(e2, kk);
          bool h = abs(det) >= 1e-20 && u >= 0.0 && v >= 0.0 && u + v <= 1.0 && dist > 0.0 && dist < R.best[k];
          R.best[k] = h ? (anyHit ? -1.0 : dist) : R.best[k];
          R.n[k] = h ? cross(e1, e2) : R.n[k];
        }
      }
      if (anyHit) {
        bool live = false;
        for (int k = 0; k < RAYS; ++k) live = live || R.best[k] > 0.0;
        if (!anyLane(live)) return;
      }
      if (side == 0) anyL = false; else anyR = false;
    }
    if (anyL && anyR) {
      bool leftFirst = dot(lmin + lmax - rmin - rmax, dPacket) <= 0.0;
      uint pushed = leftFirst ? r : l, reg = depth >> 3u;
      bool mine = lane == (depth & 7u);
      s0 = mine && reg == 0u ? pushed : s0; s1 = mine && reg == 1u ? pushed : s1;
      s2 = mine && reg == 2u ? pushed : s2; s3 = mine && reg == 3u ? pushed : s3;
      s4 = mine && reg == 4u ? pushed : s4; s5 = mine && reg == 5u ? pushed : s5;
      s6 = mine && reg == 6u ? pushed : s6; s7 = mine && reg == 7u ? pushed : s7;
      depth++;
      node = leftFirst ? l : r;
    } else if (anyL || anyR) {
      node = anyL ? l : r;
    } else {
      if (depth == 0u) break;
      --depth;
      uint reg = depth >> 3u;
      uint held = reg < 4u ? (reg < 2u ? (reg == 0u ? s0 : s1) : (reg == 2u ? s2 : s3))
                           : (reg < 6u ? (reg == 4u ? s4 : s5) : (reg == 6u ? s6 : s7));
      node = subgroupShuffle(held, depth & 7u);
    }
  }
}

vec3 direction(uvec2 pixel) {
  vec2 ndc = vec2(2.0 * (float(pixel.x) + 0.5) / float(p.size.x) - 1.0, 1.0 - 2.0 * (float(pixel.y) + 0.5) / float(p.size.y));
  return normalize(p.forward.xyz + ndc.x * p.right.xyz + ndc.y * p.up.xyz);
}

void main() {
  uint idx = gl_LocalInvocationIndex, sg = idx >> 3u, ln = idx & 7u;
  uvec2 base = gl_WorkGroupID.xy * 8u + uvec2(0u, sg * uint(RAYS));
  Rays R;
  bool inside[RAYS];
  uvec2 px[RAYS];
  for (int k = 0; k < RAYS; ++k) {
    px[k] = base + uvec2(ln, uint(k));
    inside[k] = px[k].x < p.size.x && px[k].y < p.size.y;
    R.o[k] = p.eye.xyz;
    R.d[k] = direction(px[k]);
    R.best[k] = inside[k] ? 1e30 : -1.0;
  }
  traceN(R, false);
  vec3 c[RAYS];
  float nl[RAYS];
  Rays S;
  for (int k = 0; k < RAYS; ++k) {
    bool hit = inside[k] && R.best[k] < 1e30;
    c[k] = p.background.rgb;
    nl[k] = 0.0;
    vec3 n = normalize(R.n[k]);
    if (dot(n, R.d[k]) > 0.0) n = -n;
    if (hit) {
      c[k] = p.color.rgb * p.color.w * p.ambient.rgb;
      nl[k] = dot(n, p.toLight.xyz);
    }
    S.o[k] = R.o[k] + R.best[k] * R.d[k] + 1e-4 * n;
    S.d[k] = p.toLight.xyz;
    S.best[k] = hit && nl[k] > 0.0 ? 1e30 : -1.0;
  }
  traceN(S, true);
  for (int k = 0; k < RAYS; ++k) {
    if (nl[k] > 0.0 && S.best[k] > 0.0) c[k] += p.color.rgb * p.light.w * nl[k] * p.light.rgb;
    if (inside[k]) pixels[px[k].y * p.size.x + px[k].x] = vec4(c[k], 1.0);
  }
}
