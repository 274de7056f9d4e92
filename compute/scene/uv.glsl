// Texture coordinates of an analytic primitive's hit, in the record's own space: each kind's
// kindUv (geometry/kind.glsl), in float.
#ifndef VKM_UV_GLSL
#define VKM_UV_GLSL

// Also returns how many uv units one world unit spans (the larger of u and v), for mip selection.
#define VKM_UV_CASE(ID, Kind, kind, KIND, array, ANCHOR) \
  VKM_WHEN(VKM_HAS_##KIND)(case ID: return kind##Uv(array[prim.y], p, n, density);)
vec2 primitiveUV(uvec2 prim, vec3r pr, vec3r nr, out float density) {
  vec3 p = vec3(pr), n = vec3(nr);
  density = 1.0;
  switch (int(prim.x)) {
    VKM_ANALYTIC_KINDS(VKM_UV_CASE)
    default: return vec2(0);
  }
}

#endif
