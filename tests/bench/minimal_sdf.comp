// A minimal one-file sphere tracer for the all-SDF scene (scenes/bench_sdf.json with its ground
// marched as an SDF plane), the yardstick of `bench_minimal --sdf`: the scene's shapes written into
// one distance function (a smooth union of two spheres, a torus, a rounded box, the ground y = 0),
// plain sphere tracing of their union (hit below 1e-4 t, 128 steps, 1e4 far), tetrahedron normals,
// one point light with a hard shadow marched through the same union, Lambert + Phong, 1 sample per
// pixel, one dispatch. Materials come from the scene (the benchmark reads them); the shapes are
// this scene's, as such a shader has them. It computes the image the engine does, up to where
// the two marches stop (the benchmark prints the difference).
#version 460
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) writeonly buffer Image { vec4 pixels[]; };
layout(std140, binding = 1) uniform Params {
  vec4 eye;
  vec4 right;         // scaled by tan(fov/2) * aspect
  vec4 up;            // scaled by tan(fov/2)
  vec4 forward;
  vec4 light;         // position
  vec4 lightColor;
  vec4 ambient;       // rgb I_a
  vec4 background;
  vec4 colorKa[4];    // by material: ground, blob, torus, box; rgb, k_a
  vec4 specularKs[4]; // rgb, k_s
  vec4 kdShininess[4];
  uvec4 size;         // width, height
} p;

const float kThreshold = 1e-4;  // relative to t (scene quality.sdf_threshold)
const int kMaxSteps = 128;
const float kFar = 1e4;

float smoothUnion(float a, float b, float k) {
  float h = max(k - abs(a - b), 0.0) / k;
  return min(a, b) - h * h * k * 0.25;
}
vec3 rotateX(vec3 q, float a) { float c = cos(a), s = sin(a); return vec3(q.x, c * q.y - s * q.z, s * q.y + c * q.z); }
vec3 rotateY(vec3 q, float a) { float c = cos(a), s = sin(a); return vec3(c * q.x + s * q.z, q.y, -s * q.x + c * q.z); }
float roundBox(vec3 q, vec3 halfSize, float r) {
  vec3 d = abs(q) - (halfSize - r);
  return length(max(d, 0.0)) + min(max(d.x, max(d.y, d.z)), 0.0) - r;
}

// The union's distance at x, and in `material` the nearest shape's material.
float sceneDistance(vec3 x, out int material) {
  float ground = x.y;
  float blob = smoothUnion(length(x - vec3(-0.5, 0.8, 0.0)) - 0.7, length(x - vec3(0.5, 1.0, 0.0)) - 0.6, 0.4);
  vec3 t = rotateX(x - vec3(2.0, 0.6, 0.0), radians(-60.0));
  float torus = length(vec2(length(t.xz) - 0.6, t.y)) - 0.2;
  float box = roundBox(rotateY(x - vec3(-2.0, 0.4, 0.3), radians(-30.0)), vec3(0.4), 0.1);
  float d = ground;
  material = 0;
  if (blob < d) { d = blob; material = 1; }
  if (torus < d) { d = torus; material = 2; }
  if (box < d) { d = box; material = 3; }
  return d;
}

// The first t in [t0, tMax] where the union comes within the threshold, or -1.
float march(vec3 o, vec3 d, float t0, float tMax, out int material) {
  float t = t0;
  for (int i = 0; i < kMaxSteps && t <= tMax; ++i) {
    float h = sceneDistance(o + t * d, material);
    if (h < kThreshold * t) return t;
    t += h;
  }
  return -1.0;
}

vec3 normalAt(vec3 x, float eps) {
  int m;
  vec3 n = vec3(0);
  for (int k = 0; k < 4; ++k) {
    vec3 e = vec3(k == 0 || k == 3 ? 1.0 : -1.0, k >= 2 ? 1.0 : -1.0, k == 1 || k == 3 ? 1.0 : -1.0);
    n += e * sceneDistance(x + e * eps, m);
  }
  return normalize(n);
}

void main() {
  uvec2 pixel = gl_GlobalInvocationID.xy;
  if (pixel.x >= p.size.x || pixel.y >= p.size.y) return;
  vec2 ndc = vec2(2.0 * (float(pixel.x) + 0.5) / float(p.size.x) - 1.0, 1.0 - 2.0 * (float(pixel.y) + 0.5) / float(p.size.y));
  vec3 o = p.eye.xyz;
  vec3 d = normalize(p.forward.xyz + ndc.x * p.right.xyz + ndc.y * p.up.xyz);
  int m;
  float t = march(o, d, 0.0, kFar, m);
  vec3 color = p.background.rgb;
  if (t >= 0.0) {
    vec3 x = o + t * d;
    float threshold = kThreshold * t;
    vec3 n = normalAt(x, 0.5 * threshold);
    if (dot(n, d) > 0.0) n = -n;
    vec3 base = p.colorKa[m].rgb;
    color = base * p.colorKa[m].w * p.ambient.rgb;
    vec3 toLight = p.light.xyz - x;
    float dist = length(toLight);
    vec3 l = toLight / dist;
    float nl = dot(n, l);
    int blocker;
    if (nl > 0.0 && march(x + n * (4.0 * threshold), l, 0.0, dist, blocker) < 0.0) {
      vec3 r = 2.0 * nl * n - l;
      float rv = dot(r, -d);
      vec3 lit = base * p.kdShininess[m].x * nl;
      if (rv > 0.0 && p.specularKs[m].w > 0.0) lit += p.specularKs[m].rgb * p.specularKs[m].w * pow(rv, p.kdShininess[m].y);
      color += p.lightColor.rgb * lit;
    }
  }
  pixels[pixel.y * p.size.x + pixel.x] = vec4(color, 0.0);
}
