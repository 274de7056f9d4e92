// Probe pass for tests: the distance of SDF object `probeObject` at each input point, evaluated
// by the scene's generated code.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "../scene/bindings.glsl"
#include "../sdf/march.glsl"

layout(local_size_x = VKM_WORKGROUP_LINEAR) in;
layout(std430, set = 0, binding = VKM_BINDING_PROBE_INPUT) readonly buffer ProbeInput { ProbeRay probePoints[]; };
layout(std430, set = 0, binding = VKM_BINDING_PROBE_OUTPUT) writeonly buffer ProbeOutput { ProbeHit probeDistances[]; };
layout(push_constant) uniform ProbePush { uint probeCount; uint probeObject; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= probeCount) return;
  ProbeHit result;
  result.primitive = probeObject;
  result.anyHit = 0u;
  result.steps = 0u;
  result.triangle = 0u;
  result.normalT = vec4r(0, 0, 0, sdfDistance(probeObject, vec3r(probePoints[i].origin.xyz)));
  probeDistances[i] = result;
}
