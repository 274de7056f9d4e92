// Experiment: packet traversal, one subgroup = one packet of rays, uniform control flow.
#version 460
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) writeonly buffer Image { vec4 pixels[]; };
layout(std430, binding = 1) readonly buffer Nodes { float nodeF[]; };
layout(std430, binding = 2) readonly buffer Triangles { float triF[]; };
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

bool box(vec3 lo, vec3 hi, vec3 o, vec3 inv, float tMax, out float tNear) {
  vec3 a = (lo - o) * inv, b = (hi - o) * inv;
  vec3 n = min(a, b), f = max(a, b);
  tNear = max(max(n.x, n.y), max(n.z, 0.0));
  return tNear <= min(min(f.x, f.y), min(f.z, tMax));
}

// Closest hit (or any, for shadows) for the packet; lanes with enabled == false take no part.
float trace(vec3 o, vec3 d, bool enabled, bool anyHit, out vec3 normal) {
  uint lane = gl_SubgroupInvocationID;
  vec3 inv = 1.0 / d;
  float best = enabled ? 1e30 : -1.0;
  normal = vec3(0);
  uint stack[64];
  uint depth = 0u, node = floatBitsToUint(p.eye.w);
  if (!subgroupAny(enabled)) return best;
  for (;;) {
    float a = nodeF[node * 16u + lane], b = nodeF[node * 16u + 8u + lane];
    vec3 lmin = vec3(BC(a, 0), BC(a, 1), BC(a, 2)), lmax = vec3(BC(a, 4), BC(a, 5), BC(a, 6));
    vec3 rmin = vec3(BC(b, 0), BC(b, 1), BC(b, 2)), rmax = vec3(BC(b, 4), BC(b, 5), BC(b, 6));
    uint l = floatBitsToUint(BC(a, 3)), r = floatBitsToUint(BC(a, 7));
    float tl, tr;
    bool hl = box(lmin, lmax, o, inv, best, tl);
    bool hr = r != EMPTY && box(rmin, rmax, o, inv, best, tr);
    bool anyL = subgroupAny(hl), anyR = subgroupAny(hr);
    for (int side = 0; side < 2; ++side) {
      uint ref = side == 0 ? l : r;
      if (!(side == 0 ? anyL : anyR) || (ref & LEAF) == 0u) continue;
      uint first = ref & 0x07ffffffu, count = ((ref >> 27) & 15u) + 1u;
      for (uint i = first; i < first + count; ++i) {
        float ta = triF[i * 12u + lane], tb = triF[i * 12u + 8u + (lane & 3u)];
        vec3 v0 = vec3(BC(ta, 0), BC(ta, 1), BC(ta, 2)), v1 = vec3(BC(ta, 4), BC(ta, 5), BC(ta, 6));
        vec3 v2 = vec3(BC(tb, 0), BC(tb, 1), BC(tb, 2));
        vec3 e1 = v1 - v0, e2 = v2 - v0, q = cross(d, e2);
        float det = dot(e1, q);
        float f = 1.0 / det;
        vec3 s = o - v0;
        float u = f * dot(s, q);
        vec3 k = cross(s, e1);
        float v = f * dot(d, k), dist = f * dot(e2, k);
        if (abs(det) >= 1e-20 && u >= 0.0 && v >= 0.0 && u + v <= 1.0 && dist > 0.0 && dist < best) {
          best = anyHit ? -1.0 : dist;
          normal = cross(e1, e2);
        }
      }
      if (anyHit && !subgroupAny(best > 0.0)) return -1.0;
      if (side == 0) anyL = false; else anyR = false;
    }
    if (anyL && anyR) {
      uint preferLeft = subgroupBallotBitCount(subgroupBallot(hl && (!hr || tl <= tr)));
      uint preferRight = subgroupBallotBitCount(subgroupBallot(hr && (!hl || tr < tl)));
      bool leftFirst = preferLeft >= preferRight;
      stack[depth++] = leftFirst ? r : l;
      node = leftFirst ? l : r;
    } else if (anyL || anyR) {
      node = anyL ? l : r;
    } else {
      if (depth == 0u) break;
      node = stack[--depth];
    }
  }
  return best;
}

void main() {
  uvec2 pixel = gl_GlobalInvocationID.xy;
  bool inside = pixel.x < p.size.x && pixel.y < p.size.y;
  vec2 ndc = vec2(2.0 * (float(pixel.x) + 0.5) / float(p.size.x) - 1.0, 1.0 - 2.0 * (float(pixel.y) + 0.5) / float(p.size.y));
  vec3 o = p.eye.xyz;
  vec3 d = normalize(p.forward.xyz + ndc.x * p.right.xyz + ndc.y * p.up.xyz);
  vec3 n;
  float t = trace(o, d, inside, false, n);
  vec3 c = p.background.rgb;
  bool hit = inside && t < 1e30;
  bool lit = false;
  float nl = 0.0;
  vec3 hitPoint = o + t * d;
  if (hit) {
    n = normalize(n);
    if (dot(n, d) > 0.0) n = -n;
    c = p.color.rgb * p.color.w * p.ambient.rgb;
    nl = dot(n, p.toLight.xyz);
    hitPoint += 1e-4 * n;
  }
  vec3 unused;
  bool wantShadow = hit && nl > 0.0;
  float s = trace(hitPoint, p.toLight.xyz, wantShadow, true, unused);
  if (wantShadow && s > 0.0) c += p.color.rgb * p.light.w * nl * p.light.rgb;
  if (inside) pixels[pixel.y * p.size.x + pixel.x] = vec4(c, 1.0);
}
