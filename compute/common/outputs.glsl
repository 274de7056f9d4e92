// A render pass's per-pixel outputs: the accumulator, the SDF step counts (VKM_SDF_STATS), the
// auxiliary outputs (VKM_AOVS, scene/aov.glsl) and the refinement pass's pixel list (VKM_REFINE_LIST). Bound storage buffers, or, for images whose
// buffers exceed the device's maxStorageBufferRange (VKM_OUTPUT_ADDRESSES: 3840 x 2160 and up
// on lavapipe), device addresses from the push constants, which have no range limit. Include it
// after the push-constant block `params`.
#ifndef VKM_OUTPUTS_GLSL
#define VKM_OUTPUTS_GLSL
#if VKM_OUTPUT_ADDRESSES
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require
layout(buffer_reference, std430, buffer_reference_align = 16) buffer AccumulatorRef { vec4 v[]; };
#define accumulator AccumulatorRef(uvec2(params.outputLo, params.outputHi)).v
#if VKM_SDF_STATS
layout(buffer_reference, std430, buffer_reference_align = 16) buffer SdfStatsRef { uvec4 v[]; };
#define sdfStats SdfStatsRef(uvec2(params.sdfStatsLo, params.sdfStatsHi)).v
#endif
#if VKM_AOVS
layout(buffer_reference, std430, buffer_reference_align = 16) buffer AovRef { vec4 v[]; };
#define aovs AovRef(uvec2(params.aovLo, params.aovHi)).v
#endif
#if VKM_REFINE_LIST
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer RefineListRef {
  uint count;
  uint pixels[];
};
#define refineCount RefineListRef(uvec2(params.refineLo, params.refineHi)).count
#define refinePixels RefineListRef(uvec2(params.refineLo, params.refineHi)).pixels
#endif
#else
layout(std430, set = 0, binding = VKM_BINDING_OUTPUT) buffer AccumulatorBuffer { vec4 accumulator[]; };
#if VKM_SDF_STATS
layout(std430, set = 0, binding = VKM_BINDING_SDF_STATS) buffer SdfStatsBuffer { uvec4 sdfStats[]; };
#endif
#if VKM_AOVS
layout(std430, set = 0, binding = VKM_BINDING_AOVS) buffer AovBuffer { vec4 aovs[]; };
#endif
#if VKM_REFINE_LIST
layout(std430, set = 0, binding = VKM_BINDING_REFINE_LIST) readonly buffer RefineListBuffer {
  uint refineCount;
  uint refinePixels[];
};
#endif
#endif

#if VKM_AOVS
#include "../scene/aov.glsl"

// Adds one pixel's sums of this invocation's samples to its AOV sums; the first pass overwrites them.
void writeAovs(uint index, bool firstPass, AovSum sum) {
  uint base = 3u * index;
  vec4 a = vec4(0), b = vec4(0), c = vec4(0);
  if (!firstPass) {
    a = aovs[base];
    b = aovs[base + 1u];
    c = aovs[base + 2u];
  }
  uint id = floatBitsToUint(c.w);
  aovs[base] = vec4(a.xyz + sum.position, a.w + float(sum.hits));
  aovs[base + 1u] = vec4(b.xyz + sum.normal, b.w + sum.depth);
  aovs[base + 2u] = vec4(c.rgb + sum.albedo, uintBitsToFloat(id != 0u ? id : sum.id));
}
#endif

#endif
