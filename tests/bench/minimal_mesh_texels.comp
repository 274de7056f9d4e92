// minimal_mesh.comp with the two changes that pay on lavapipe: nodes and triangles fetched from
// uniform texel buffers (a texel per lane in vector code, where a storage-buffer load becomes
// eight bounds-checked scalar loads) and slab min/max written as selects (one instruction each
// instead of three with the NaN fix-up). Same tree, same rays, same image.
#version 460
#extension GL_EXT_samplerless_texture_functions : require
layout(local_size_x = 8, local_size_y = 8) in;

struct Node { vec4 leftMin; vec4 leftMax; vec4 rightMin; vec4 rightMax; };
struct Triangle { vec4 v0; vec4 v1; vec4 v2; };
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

// Closest hit (or any, for shadows): returns t, and the face normal in n.
float trace(vec3 o, vec3 d, bool anyHit, out vec3 normal) {
  vec3 inv = 1.0 / d;
  float best = 1e30;
  normal = vec3(0);
  uint stack[64];
  uint depth = 0u, node = floatBitsToUint(p.eye.w);
  for (;;) {
    int nt = int(node) * 4;
    Node n = Node(texelFetch(nodeTexels, nt), texelFetch(nodeTexels, nt + 1), texelFetch(nodeTexels, nt + 2),
                  texelFetch(nodeTexels, nt + 3));
    uint l = floatBitsToUint(n.leftMin.w), r = floatBitsToUint(n.leftMax.w);
    float tl, tr;
    bool hl = box(n.leftMin.xyz, n.leftMax.xyz, o, inv, best, tl);
    bool hr = r != EMPTY && box(n.rightMin.xyz, n.rightMax.xyz, o, inv, best, tr);
    for (int side = 0; side < 2; ++side) {
      uint ref = side == 0 ? l : r;
      if (!(side == 0 ? hl : hr) || (ref & LEAF) == 0u) continue;
      uint first = ref & 0x07ffffffu, count = ((ref >> 27) & 15u) + 1u;
      for (uint i = first; i < first + count; ++i) {
        int tt = int(i) * 3;
        Triangle t = Triangle(texelFetch(triangleTexels, tt), texelFetch(triangleTexels, tt + 1),
                              texelFetch(triangleTexels, tt + 2));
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
