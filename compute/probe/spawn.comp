// Probe pass for tests of ray spawning: traces each input ray to its closest hit, starts a ray
// there as every secondary ray starts (spawnOrigin, to the side facing the incoming ray) in a
// pseudo-random direction of that side's geometric hemisphere, and reports what the spawned ray hits.
// anyHit = 1 when it hits the primitive it left: a self-intersection, on a convex shape a defect.
#version 460
#extension GL_GOOGLE_include_directive : require
#if VKM_IMAGE_TEXTURE_COUNT > 0
#extension GL_EXT_nonuniform_qualifier : require
#endif

#include "../scene/bindings.glsl"
#include "../scene/surface.glsl"
#include "../common/random.glsl"

layout(local_size_x = VKM_WORKGROUP_LINEAR) in;
layout(std430, set = 0, binding = VKM_BINDING_PROBE_INPUT) readonly buffer ProbeInput { ProbeRay probeRays[]; };
layout(std430, set = 0, binding = VKM_BINDING_PROBE_OUTPUT) writeonly buffer ProbeOutput { ProbeHit probeHits[]; };
layout(push_constant) uniform ProbePush { uint probeCount; uint probeObject; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= probeCount) return;
  Ray ray = Ray(vec3r(probeRays[i].origin.xyz), vec3r(probeRays[i].direction.xyz));
  Hit hit = traceClosest(ray, R(0.0), VKM_REAL_MAX);
  ProbeHit result;
  result.primitive = VKM_NO_HIT;
  result.anyHit = 0u;
  result.steps = 0u;
  result.triangle = 0u;
  result.normalT = vec4r(0, 0, 0, -1);
  if (hit.primitive != VKM_NO_HIT) {
    Surface surf = surfaceAt(ray, hit);
    vec3r n = dot(surf.geometric, ray.direction) > R(0.0) ? -surf.geometric : surf.geometric;
    // A direction of n's hemisphere from three hashes (uniform enough for a property test).
    uint h = pcgHash(i * 3u + 0x9e3779b9u);
    vec3r d = vec3r(real(h & 1023u), real((h >> 10) & 1023u), real((h >> 20) & 1023u)) / R(511.5) - vec3r(1);
    if (dot(d, d) < R(1e-6)) d = n;
    d = normalize(d);
    if (dot(d, n) < R(0.0)) d = -d;
    Ray spawned = Ray(spawnOrigin(surf, n), d);
    Hit again = traceClosest(spawned, R(0.0), VKM_REAL_MAX);
    result.primitive = again.primitive;
    result.anyHit = again.primitive == hit.primitive ? 1u : 0u;
    result.normalT = vec4r(n, again.t);
  }
  probeHits[i] = result;
}
