// The render pass for scenes whose mesh instances are traced in packets (VKM_MESH_PACKETS): an
// invocation shades a column of VKM_PACKET_RAYS pixels of its tile, so a subgroup of 8 holds an
// 8 x VKM_PACKET_RAYS block, and the block's camera rays, then its shadow rays light by light,
// cross the mesh together (mesh/packet.glsl). Analytic primitives are traced ray by ray as in
// render.comp, and the shading is render.comp's: primary rays and direct light only (the
// renderer picks this pass for scenes without reflection, transparency, SDF objects or Warn
// lights, in float, on 8-lane subgroups). Control flow stays uniform across the subgroup: pixels
// outside the tile ride along with their rays disabled.
#version 460
#extension GL_GOOGLE_include_directive : require
#if !VKM_MESH_PACKETS
#error "render_packets.comp is the VKM_MESH_PACKETS render pass"
#endif
#if VKM_IMAGE_TEXTURE_COUNT > 0
#extension GL_EXT_nonuniform_qualifier : require
#endif

#extension GL_EXT_control_flow_attributes : require
#include "scene/bindings.glsl"
#include "camera.glsl"
#include "lighting/classic.glsl"
#include "mesh/packet.glsl"

#define N VKM_PACKET_RAYS
layout(local_size_x = VKM_WORKGROUP_X, local_size_y = VKM_WORKGROUP_Y / N) in;
layout(std430, set = 0, binding = VKM_BINDING_COUNTERS) buffer CounterBuffer { uint counters[]; };
layout(push_constant) uniform PushBlock { DispatchParams params; };
#include "common/tile_blocks.glsl"
#include "common/outputs.glsl"

// Closest hits of the packet's rays: analytic primitives ray by ray, then the mesh as a packet
// below each ray's analytic hit. Rays of pixels outside the tile (inside[k] false) find nothing.
void traceClosestPacket(Ray rays[N], bool inside[N], out Hit hits[N]) {
  real best[N];
  [[unroll]] for (int k = 0; k < N; ++k) {
    hits[k] = inside[k] ? traceClosest(rays[k], R(0.0), VKM_REAL_MAX) : VKM_MISS(R(-1.0));
    best[k] = hits[k].t;
  }
  bool found[N];
  uint instance[N], triangle[N];
  vec2r barycentric[N];
  tracePacket(rays, R(0.0), /* anyHit= */ false, best, found, instance, triangle, barycentric);
  [[unroll]] for (int k = 0; k < N; ++k) {
    if (!found[k]) continue;
    // The instance's id and material override (MeshInstance.id: its index in the scene).
#if VKM_MESH_ONE_INSTANCE
    uint id = meshInstances[0].id, material = meshInstances[0].material;
#else
    uint id = meshInstances[instance[k]].id, material = meshInstances[instance[k]].material;
#endif
    hits[k] = Hit(best[k], meshPrimitiveBase() + id, material, triangle[k], barycentric[k]);
    resolveMeshMaterial(hits[k]);
  }
}

// The block's shadow rays towards light l as one packet (lightContribution's rules), and what each
// lit pixel gains.
void addLightPacket(uint l, bool shaded[N], Surface surf[N], Material mat[N], vec3r n[N], vec3r viewDir[N],
                    vec3r shadowOrigin[N], inout vec3r radiance[N], inout uint rays[N]) {
  Light light = lights[l];
  LightSample ls[N];
  real nDotL[N], tMax[N];
  bool lit[N];
  Ray shadow[N];
  [[unroll]] for (int k = 0; k < N; ++k) {
    lit[k] = false;
    tMax[k] = R(-1.0);
    shadow[k] = Ray(vec3r(0), vec3r(0, 0, 1));
    if (!shaded[k]) continue;
    ls[k] = sampleLight(light, surf[k].position, n[k]);
    nDotL[k] = dot(n[k], ls[k].toLight);
    lit[k] = lightSampleCounts(ls[k], nDotL[k]);
  }
#if VKM_HAS_SHADOWS
  if ((light.flags & VKM_LIGHT_CASTS_SHADOWS) != 0u) {
    [[unroll]] for (int k = 0; k < N; ++k) {
      if (!lit[k]) continue;
      ++rays[k];
      real segment = shadowSegment(ls[k], shadowOrigin[k]);
      shadow[k] = Ray(shadowOrigin[k], ls[k].toLight);
      lit[k] = !traceAnyOf(shadow[k], R(0.0), segment, /* sdf= */ true, l);  // analytic occluders
      tMax[k] = lit[k] ? segment : R(-1.0);
    }
    bool occluded[N];
    uint instance[N], triangle[N];
    vec2r barycentric[N];
    tracePacket(shadow, R(0.0), /* anyHit= */ true, tMax, occluded, instance, triangle, barycentric);
    [[unroll]] for (int k = 0; k < N; ++k) lit[k] = lit[k] && !occluded[k];
  }
#endif
  [[unroll]] for (int k = 0; k < N; ++k)
    if (lit[k]) radiance[k] += ls[k].radiance * lightTerm(ls[k], mat[k], n[k], viewDir[k], nDotL[k]);
}

// One sample of the block: its camera rays traced as a packet, the hits shaded (render.comp's
// traceSample and shadeClassic: the surface, the ambient term, then light by light).
void samplePacket(uvec2 pixel[N], bool inside[N], uint s, out vec3r radiance[N], inout uint rays[N]
#if VKM_AOVS
                  , inout AovSum aov[N]
#endif
) {
  Ray camera[N];
  [[unroll]] for (int k = 0; k < N; ++k) {
    camera[k] = cameraRay(samplePosition(pixel[k], s));
    rays[k] += inside[k] ? 1u : 0u;
  }
  Hit hit[N];
  traceClosestPacket(camera, inside, hit);

  Surface surf[N];
  Material mat[N];
  vec3r n[N], viewDir[N], shadowOrigin[N];
  bool shaded[N], anyShaded = false;
  [[unroll]] for (int k = 0; k < N; ++k) {
    shaded[k] = hit[k].primitive != VKM_NO_HIT;
#if VKM_TRANSPARENT_BACKGROUND
    radiance[k] = vec3r(0);  // alpha 0 there: the background is left to the compositor
#else
    radiance[k] = vec3r(scene.background.rgb);
#endif
    anyShaded = anyShaded || shaded[k];
  }
  // A loop run once or not at all, not an `if`: llvmpipe runs both sides of every `if` under a
  // mask but skips a loop whose condition holds on no lane, so a block of background costs nothing.
  for (uint once = packetAnyLane(anyShaded) ? 0u : 1u; once < 1u; ++once) {
    [[unroll]] for (int k = 0; k < N; ++k) {
      if (!shaded[k]) continue;
      cameraHitShading(camera[k], hit[k], surf[k], viewDir[k], n[k], mat[k]);
#if VKM_AOVS
      addPrimaryHit(aov[k], camera[k], hit[k], surf[k], n[k], mat[k]);
#endif
      radiance[k] = unlitTerm(mat[k], n[k]);
      shadowOrigin[k] = shadowRayOrigin(camera[k], hit[k], surf[k], n[k]);
    }
    for (uint l = 0u; l < kLightCount; ++l)
      addLightPacket(l, shaded, surf, mat, n, viewDir, shadowOrigin, radiance, rays);
  }
}

void main() {
  uvec2 block;
  bool inTile = tileBlock(params, block);
  uvec2 column = block + gl_LocalInvocationID.xy * uvec2(1u, N);
  uvec2 pixel[N];
  bool inside[N];
  vec3r sum[N];
  uint rays[N];
  [[unroll]] for (int k = 0; k < N; ++k) {
    uvec2 local = column + uvec2(0u, uint(k));
    inside[k] = inTile && local.x < params.tileWidth && local.y < params.tileHeight;
    pixel[k] = uvec2(params.tileX, params.tileY) + min(local, uvec2(params.tileWidth - 1u, params.tileHeight - 1u));
    sum[k] = vec3r(0);
    rays[k] = 0u;
  }
  uint nonFinite = 0u, clamped = 0u;
#if VKM_AOVS
  AovSum aov[N];
  [[unroll]] for (int k = 0; k < N; ++k) aov[k] = kNoAovs;
#endif
#if VKM_ONE_SAMPLE_PASS
  {  // one sample a dispatch (CPU devices): no sample loop, as in render.comp
    uint s = params.sampleBegin;
#else
  for (uint s = params.sampleBegin; s < params.sampleEnd; ++s) {
#endif
    vec3r radiance[N];
#if VKM_AOVS
    samplePacket(pixel, inside, s, radiance, rays, aov);
#else
    samplePacket(pixel, inside, s, radiance, rays);
#endif
    [[unroll]] for (int k = 0; k < N; ++k) {
      if (any(isnan(radiance[k])) || any(isinf(radiance[k]))) {
        uint bad = 0u, over = 0u;
        radiance[k] = storableRadiance(radiance[k], bad, over);
        nonFinite += inside[k] ? bad : 0u;
        clamped += inside[k] ? over : 0u;
      }
      sum[k] += radiance[k];
    }
  }
  [[unroll]] for (int k = 0; k < N; ++k) {
    if (!inside[k]) continue;
    uint index = pixel[k].y * scene.imageWidth + pixel[k].x;
    vec4 previous = params.firstPass != 0u ? vec4(0) : accumulator[index];
    accumulator[index] = storableSum(previous + vec4(vec3(sum[k]), float(rays[k])), clamped);
#if VKM_AOVS
    writeAovs(index, params.firstPass != 0u, aov[k]);
#endif
  }
  if (nonFinite != 0u) atomicAdd(counters[params.counterSlot * VKM_COUNTER_COUNT + VKM_COUNTER_NONFINITE], nonFinite);
  if (clamped != 0u) atomicAdd(counters[params.counterSlot * VKM_COUNTER_COUNT + VKM_COUNTER_CLAMPED], clamped);
}
