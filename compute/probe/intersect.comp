// Probe pass for tests: traces each input ray against the scene with the render pass's own
// intersection and surface code, and writes the closest hit, its normal and the any-hit answer.
#version 460
#extension GL_GOOGLE_include_directive : require
#if VKM_IMAGE_TEXTURE_COUNT > 0
#extension GL_EXT_nonuniform_qualifier : require
#endif

#include "../scene/bindings.glsl"
#include "../scene/surface.glsl"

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
  result.primitive = hit.primitive;
#if VKM_HAS_SDF && VKM_SDF_STATS
  result.steps = gSdfSteps;
#else
  result.steps = 0u;
#endif
  result.anyHit = traceAny(ray, R(0.0), VKM_REAL_MAX) ? 1u : 0u;
#if VKM_HAS_MESH
  result.triangle = hit.primitive != VKM_NO_HIT ? hit.triangle : 0u;
#else
  result.triangle = 0u;
#endif
  result.normalT = vec4r(0, 0, 0, hit.t);
  if (hit.primitive != VKM_NO_HIT) result.normalT.xyz = surfaceAt(ray, hit).normal;
  probeHits[i] = result;
}
