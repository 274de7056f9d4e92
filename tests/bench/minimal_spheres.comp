// A minimal one-file compute shader for the spheres scene, the yardstick of `bench_minimal`: spheres
// from a storage buffer with a run-time count, the ground plane y = 0, one point light with
// constant attenuation, one shadow ray, Lambert + Phong, 1 sample per pixel, one dispatch. It
// computes the same image as the engine (the benchmark prints the difference).
#version 460
layout(local_size_x = 8, local_size_y = 8) in;

struct MinimalSphere {
  vec4 centerRadius;
  vec4 colorKa;      // rgb, k_a
  vec4 specularKs;   // rgb, k_s
  vec4 kdShininess;  // k_d, n
};
layout(std430, binding = 0) writeonly buffer Image { vec4 pixels[]; };
layout(std430, binding = 1) readonly buffer Spheres { MinimalSphere spheres[]; };
layout(std140, binding = 2) uniform Params {
  vec4 eye;          // xyz, w sphere count
  vec4 right;        // scaled by tan(fov/2) * aspect
  vec4 up;           // scaled by tan(fov/2)
  vec4 forward;
  vec4 light;        // position, w unused
  vec4 lightColor;
  vec4 ambient;      // rgb I_a
  vec4 background;
  vec4 ground;       // rgb colour, k_a  (k_d in groundKd.x)
  vec4 groundKd;
  uvec4 size;        // width, height
} p;

float hitSphere(vec3 o, vec3 d, vec4 s) {
  vec3 oc = o - s.xyz;
  float b = dot(oc, d);
  float c = dot(oc, oc) - s.w * s.w;
  float h = b * b - c;
  if (h < 0.0) return 1e30;
  h = sqrt(h);
  float t = -b - h;
  if (t > 0.0) return t;
  t = -b + h;
  return t > 0.0 ? t : 1e30;
}

void main() {
  uvec2 pixel = gl_GlobalInvocationID.xy;
  if (pixel.x >= p.size.x || pixel.y >= p.size.y) return;
  vec2 ndc = vec2(2.0 * (float(pixel.x) + 0.5) / float(p.size.x) - 1.0, 1.0 - 2.0 * (float(pixel.y) + 0.5) / float(p.size.y));
  vec3 o = p.eye.xyz;
  vec3 d = normalize(p.forward.xyz + ndc.x * p.right.xyz + ndc.y * p.up.xyz);
  int count = int(p.eye.w);
  float tBest = 1e30;
  int id = -1;
  for (int i = 0; i < count; ++i) {
    float t = hitSphere(o, d, spheres[i].centerRadius);
    if (t < tBest) { tBest = t; id = i; }
  }
  float tPlane = -o.y / d.y;
  if (tPlane > 0.0 && tPlane < tBest) { tBest = tPlane; id = count; }
  vec3 color = p.background.rgb;
  if (id >= 0) {
    vec3 x = o + tBest * d;
    vec3 n = vec3(0, 1, 0);
    vec3 base = p.ground.rgb, spec = vec3(0);
    float ka = p.ground.w, kd = p.groundKd.x, ks = 0.0, shininess = 1.0;
    if (id < count) {
      MinimalSphere s = spheres[id];
      n = (x - s.centerRadius.xyz) / s.centerRadius.w;
      base = s.colorKa.rgb; ka = s.colorKa.w; spec = s.specularKs.rgb; ks = s.specularKs.w;
      kd = s.kdShininess.x; shininess = s.kdShininess.y;
    }
    if (dot(n, d) > 0.0) n = -n;
    color = base * ka * p.ambient.rgb;
    vec3 toLight = p.light.xyz - x;
    float dist = length(toLight);
    vec3 l = toLight / dist;
    float nl = dot(n, l);
    if (nl > 0.0) {
      vec3 so = x + n * (2e-5 * max(max(abs(x.x), abs(x.y)), max(abs(x.z), tBest)));
      bool shadowed = false;
      for (int i = 0; i < count && !shadowed; ++i) shadowed = hitSphere(so, l, spheres[i].centerRadius) < dist;
      if (!shadowed) {
        vec3 r = 2.0 * nl * n - l;
        float rv = dot(r, -d);
        vec3 lit = base * kd * nl;
        if (rv > 0.0 && ks > 0.0) lit += spec * ks * pow(rv, shininess);
        color += p.lightColor.rgb * lit;
      }
    }
  }
  pixels[pixel.y * p.size.x + pixel.x] = vec4(color, 0.0);
}
