// A minimal one-file compute shader for one mesh, the yardstick of `bench_mesh_minimal`: the
// engine's packed BVH (nodes with both children's boxes) and triangles in storage buffers, a
// stack traversal nearer child first, Moller-Trumbore triangles, Lambert under one directional
// light with a shadow ray, 1 sample per pixel, one dispatch. No instances, no watertightness.
#version 460
layout(local_size_x = 8, local_size_y = 8) in;

struct Node { vec4 leftMin; vec4 leftMax; vec4 rightMin; vec4 rightMax; };
struct Triangle { vec4 v0; vec4 v1; vec4 v2; };
layout(std430, binding = 0) writeonly buffer Image { vec4 pixels[]; };
layout(std430, binding = 1) readonly buffer Nodes { Node nodes[]; };
layout(std430, binding = 2) readonly buffer Triangles { Triangle triangles[]; };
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

bool box(vec3 lo, vec3 hi, vec3 o, vec3 inv, float tMax, out float tNear) {
  vec3 a = (lo - o) * inv, b = (hi - o) * inv;
  vec3 n = min(a, b), f = max(a, b);
  tNear = max(max(n.x, n.y), max(n.z, 0.0));
  return tNear <= min(min(f.x, f.y), min(f.z, tMax));
}

// Closest hit (or any, for shadows): returns t, and the face normal in n.
float trace(vec3 o, vec3 d, bool anyHit, out vec3 normal) {
  vec3 inv = 1.0 / d;
  float best = 1e30;
  normal = vec3(0);
  uint stack[64];
  uint depth = 0u, node = floatBitsToUint(p.eye.w);
  for (;;) {
    Node n = nodes[node];
    uint l = floatBitsToUint(n.leftMin.w), r = floatBitsToUint(n.leftMax.w);
    float tl, tr;
    bool hl = box(n.leftMin.xyz, n.leftMax.xyz, o, inv, best, tl);
    bool hr = r != EMPTY && box(n.rightMin.xyz, n.rightMax.xyz, o, inv, best, tr);
    for (int side = 0; side < 2; ++side) {
      uint ref = side == 0 ? l : r;
      if (!(side == 0 ? hl : hr) || (ref & LEAF) == 0u) continue;
      uint first = ref & 0x07ffffffu, count = ((ref >> 27) & 15u) + 1u;
      for (uint i = first; i < first + count; ++i) {
        Triangle t = triangles[i];
        vec3 e1 = t.v1.xyz - t.v0.xyz, e2 = t.v2.xyz - t.v0.xyz, q = cross(d, e2);
        float det = dot(e1, q);
        if (abs(det) < 1e-20) continue;
        float f = 1.0 / det;
        vec3 s = o - t.v0.xyz;
        float u = f * dot(s, q);
        vec3 k = cross(s, e1);
        float v = f * dot(d, k), dist = f * dot(e2, k);
        if (u < 0.0 || v < 0.0 || u + v > 1.0 || dist <= 0.0 || dist >= best) continue;
        best = dist;
        normal = cross(e1, e2);
        if (anyHit) return best;
      }
      if (side == 0) hl = false; else hr = false;
    }
    if (hl && hr) {
      bool leftFirst = tl <= tr;
      stack[depth++] = leftFirst ? r : l;
      node = leftFirst ? l : r;
    } else if (hl || hr) {
      node = hl ? l : r;
    } else {
      if (depth == 0u) break;
      node = stack[--depth];
    }
  }
  return best;
}

void main() {
  uvec2 pixel = gl_GlobalInvocationID.xy;
  if (pixel.x >= p.size.x || pixel.y >= p.size.y) return;
  vec2 ndc = vec2(2.0 * (float(pixel.x) + 0.5) / float(p.size.x) - 1.0, 1.0 - 2.0 * (float(pixel.y) + 0.5) / float(p.size.y));
  vec3 o = p.eye.xyz;
  vec3 d = normalize(p.forward.xyz + ndc.x * p.right.xyz + ndc.y * p.up.xyz);
  vec3 n;
  float t = trace(o, d, false, n);
  vec3 c = p.background.rgb;
  if (t < 1e30) {
    n = normalize(n);
    if (dot(n, d) > 0.0) n = -n;
    c = p.color.rgb * p.color.w * p.ambient.rgb;
    float nl = dot(n, p.toLight.xyz);
    if (nl > 0.0) {
      vec3 hitPoint = o + t * d;
      vec3 unused;
      if (trace(hitPoint + 1e-4 * n, p.toLight.xyz, true, unused) >= 1e30) c += p.color.rgb * p.light.w * nl * p.light.rgb;
    }
  }
  pixels[pixel.y * p.size.x + pixel.x] = vec4(c, 1.0);
}
