// Surface data at the closest hit, computed once: position, unit geometric normal, material.
#ifndef VKM_SURFACE_GLSL
#define VKM_SURFACE_GLSL
#include "trace.glsl"

struct Surface {
  vec3r position;
  real error;        // bound on the distance along the normal between position and the true surface
  vec3r normal;      // unit, world space, outward (meshes: the interpolated shading normal)
  vec3r geometric;   // unit, world space: the true surface's normal (meshes: the face's), for offsets
  uint material;
  vec2 uv;           // texture coordinates (0 unless the scene has textures)
  float uvDensity;   // uv units per world unit at the point (mip selection)
#if VKM_HAS_MESH && (VKM_HAS_REFLECTION || VKM_HAS_TRANSPARENCY)
  real curvature;    // meshes: mean curvature along `normal` from the vertex normals (surfaceCurvature)
#endif
};

// Kind and index in the kind's array of a primitive id: ids are sorted by kind, and the counts are
// specialization constants, so this is a few constant comparisons and no memory access.
#define VKM_KIND_OF_ID(ID, Kind, kind, KIND, array, ANCHOR) \
  if (id < base + VKM_KIND_COUNT(ID, Kind)) return uvec2(ID, id - base); \
  base += VKM_KIND_COUNT(ID, Kind);
uvec2 kindAndIndex(uint id) {
  uint base = 0u;
  VKM_ANALYTIC_KINDS(VKM_KIND_OF_ID)
  if (id < base + kSdfCount) return uvec2(VKM_PRIM_SDF, id - base);
  base += kSdfCount;
  return uvec2(VKM_PRIM_MESH, id - base);
}

#if VKM_HAS_MESH
// A mesh hit's surface: the interpolated vertex normal (the face normal where the mesh has none),
// interpolated UVs, all from object space through the instance's transform.
void meshSurface(Ray ray, Hit hit, uint instanceId, inout Surface s) {
#if VKM_MESH_ONE_INSTANCE
  // At a constant index: one load for the whole subgroup, not one per lane.
  MeshInstance inst = meshInstances[0];
#else
  MeshInstance inst = meshInstances[instanceId];
#endif
  MeshTriangleInfo info = VKM_MESH_INFO(hit.triangle);
  MeshVertex a = VKM_MESH_VERTEX(info.v0), b = VKM_MESH_VERTEX(info.v1), c = VKM_MESH_VERTEX(info.v2);
  real w1 = hit.barycentric.x, w2 = hit.barycentric.y, w0 = R(1.0) - w1 - w2;
  vec3r pa = vec3r(a.positionU.xyz), pb = vec3r(b.positionU.xyz), pc = vec3r(c.positionU.xyz);
  vec3r face = cross(pb - pa, pc - pa);
  vec3r n = w0 * vec3r(a.normalV.xyz) + w1 * vec3r(b.normalV.xyz) + w2 * vec3r(c.normalV.xyz);
  if ((info.material & VKM_MESH_FLAT) != 0u || dot(n, n) < R(1e-12)) n = face;
  s.normal = normalize(instanceNormal(inst, n));
  s.geometric = normalize(instanceNormal(inst, face));
#if VKM_HAS_REFLECTION || VKM_HAS_TRANSPARENCY
  s.curvature = R(0.0);
  // The normal curvature along each edge, (n_j - n_i).(p_j - p_i) / |p_j - p_i|^2, averaged, in
  // object units and then world ones (exact for a uniform scale); flat-shaded faces have none.
  if ((info.material & VKM_MESH_FLAT) == 0u && dot(n, n) >= R(1e-12)) {
    vec3r na = normalize(vec3r(a.normalV.xyz)), nb = normalize(vec3r(b.normalV.xyz)), nc = normalize(vec3r(c.normalV.xyz));
    vec3r eab = pb - pa, ebc = pc - pb, eca = pa - pc;
    real k = dot(nb - na, eab) / max(dot(eab, eab), R(1e-30)) + dot(nc - nb, ebc) / max(dot(ebc, ebc), R(1e-30)) +
             dot(na - nc, eca) / max(dot(eca, eca), R(1e-30));
    s.curvature = k / R(3.0) * length(instanceNormal(inst, n)) / length(n);
  }
#endif
  if (dot(s.geometric, s.normal) < R(0.0)) s.geometric = -s.geometric;  // the face's winding may disagree
#if VKM_HAS_TEXTURES
  vec2 ua = vec2(a.positionU.w, a.normalV.w), ub = vec2(b.positionU.w, b.normalV.w), uc = vec2(c.positionU.w, c.normalV.w);
  s.uv = float(w0) * ua + float(w1) * ub + float(w2) * uc;
  // uv units per object-space unit: sqrt of the uv area over the triangle's area.
  float uvArea = abs((ub.x - ua.x) * (uc.y - ua.y) - (uc.x - ua.x) * (ub.y - ua.y));
  s.uvDensity = sqrt(uvArea / max(float(length(face)), 1e-30));
#endif
}
#endif

// Outward normal of a primitive at a point given in the record's own space.
#define VKM_NORMAL_CASE(ID, Kind, kind, KIND, array, ANCHOR) \
  VKM_WHEN(VKM_HAS_##KIND)(case ID: return kind##Normal(array[index], p);)
vec3r localNormal(uvec2 prim, vec3r p) {
  uint index = prim.y;
  switch (int(prim.x)) {
    VKM_ANALYTIC_KINDS(VKM_NORMAL_CASE)
    default: return vec3r(0, 1, 0);
  }
}

#if VKM_HAS_TEXTURES
#include "uv.glsl"
#endif

#if VKM_HAS_REFLECTION || VKM_HAS_TRANSPARENCY
// Mean curvature of a primitive's surface at a point of its own space, with its outward normal
// there: what widens or narrows a ray cone reflected or refracted at it.
#define VKM_CURVATURE_CASE(ID, Kind, kind, KIND, array, ANCHOR) \
  VKM_WHEN(VKM_HAS_##KIND)(case ID: return kind##Curvature(array[index], p, n);)
real localCurvature(uvec2 prim, vec3r p, vec3r n) {
  uint index = prim.y;
  switch (int(prim.x)) {
    VKM_ANALYTIC_KINDS(VKM_CURVATURE_CASE)
    default: return R(0.0);  // SDF shapes are not estimated
  }
}
#endif

// Error bound of a hit point o + t d along the surface's normal: 16 roundoffs of the largest
// magnitude that went into it (a slab or a stable quadratic is good to a few ulps, the point's own
// rounding adds one; where t is ill-conditioned, at grazing incidence, its error runs along the
// surface, not across it). A hit through a transform, a mesh instance or an SDF anchor also carries
// the rounding of the ray's origin in the object's frame (a few roundoffs of |o| + |translation| a
// component): 4 times the bound (the spawned-ray probe failed at 16 roundoffs for an SDF sphere
// 1e5 from the origin).
// The bound is what float gives up against double in a mirror or through glass: 64 roundoffs for
// every hit put 0.15 % of whitted.json's pixels more than 1e-3 from double, 16 put 0.005 %.
// pbrt's re-projection of analytic hits onto their surface gave no sweep of the precision suite a
// better answer and cost 14 % of spheres.json's frame on llvmpipe, so it is not done.
real hitError(Ray ray, real t, vec3r p) {
  return VKM_HIT_ERROR * max(maxComponent(abs(p)), max(maxComponent(abs(ray.origin)), t * length(ray.direction)));
}

Surface surfaceAt(Ray ray, Hit hit) {
  uvec2 prim = kindAndIndex(hit.primitive);
  Surface s;
  s.position = rayAt(ray, hit.t);
  s.error = hitError(ray, hit.t, s.position);
  s.material = hit.material;
  s.uv = vec2(0);
  s.uvDensity = 1.0;
#if VKM_HAS_MESH
  if (prim.x == VKM_PRIM_MESH) {
    meshSurface(ray, hit, prim.y, s);
    s.error *= R(4.0);
    return s;
  }
#endif
#if VKM_HAS_SDF
  if (prim.x == VKM_PRIM_SDF) {
    // Central to the march's own threshold at this distance (the pixel footprint).
    real threshold = sdfThreshold(hit.t * length(ray.direction));
    // Central to the threshold, and never below a few ulps of the point (else p +- eps rounds to
    // p and the gradient is noise).
    real eps = max(R(0.5) * threshold, R(8.0) * VKM_REAL_ROUNDOFF * maxComponent(abs(s.position)));
    s.normal = sdfNormal(prim.y, s.position, eps);
    s.geometric = s.normal;
    // The march stops within the threshold of the surface, and runs in its anchor's frame (the ray's
    // origin rounded there, as through a transform).
    s.error = max(R(4.0) * s.error, R(2.0) * threshold);
    return s;
  }
#endif
  // The normal (and uv) in the record's own space: through its transform where it has one. One
  // call of each per-kind routine, not one for each path: every call is inlined, and llvmpipe
  // runs every case of their switches.
  vec3r p = s.position;
#if VKM_HAS_TRANSFORMS
  uint transform = primitives[hit.primitive].transform;
  bool moved = transform != VKM_NO_TRANSFORM;
  uint frame = moved ? transform : 0u;  // a valid index either way: both sides may be evaluated
  if (moved) {
    s.error *= R(4.0);
    p = pointToObject(s.position, frame);
  }
  vec3r localN = localNormal(prim, p);
  s.normal = normalize(moved ? normalToWorld(localN, frame) : localN);
#else
  bool moved = false;
  vec3r localN = localNormal(prim, p);
  s.normal = normalize(localN);
#endif
  s.geometric = s.normal;
#if VKM_HAS_TEXTURES
  s.uv = primitiveUV(prim, p, moved ? localN : s.normal, s.uvDensity);  // textures stick to the object
#endif
  return s;
}

#if VKM_HAS_REFLECTION || VKM_HAS_TRANSPARENCY
// Mean curvature of the surface at a hit, positive where convex along its outward normal, for the
// ray cones of the rays it spawns. Asked for only when a ray is spawned (computing it with every
// surface cost reflection.json 4 %).
real surfaceCurvature(Hit hit, Surface surf) {
  uvec2 prim = kindAndIndex(hit.primitive);
#if VKM_HAS_MESH
  if (prim.x == VKM_PRIM_MESH) return surf.curvature;
#endif
  vec3r p = surf.position, n = surf.normal;
#if VKM_HAS_TRANSFORMS
  uint transform = primitives[hit.primitive].transform;
  bool moved = transform != VKM_NO_TRANSFORM;
  uint frame = moved ? transform : 0u;
  if (moved) {
    p = pointToObject(surf.position, frame);
    n = localNormal(prim, p);
  }
  real k = localCurvature(prim, p, n);
  // Lengths scale by |normalToWorld(n)| / |n| across the surface (exact for a uniform scale).
  if (moved) k = k * length(normalToWorld(n, frame)) / length(n);
  return k;
#else
  return localCurvature(prim, p, n);
#endif
}
#endif

// Distance to push a secondary ray's origin off the surface along the normal: twice the bound on
// the hit point's error along it (surface.glsl: re-projected analytic hits, a few roundoffs of
// the point's magnitude; SDF hits, the march's threshold), so the new ray cannot start behind the
// surface it leaves. One routine for shadow, reflected and refracted rays.
real surfaceOffset(Surface surf) { return R(2.0) * surf.error; }

// Where a secondary ray leaving the surface towards `side` (its direction, or the facing normal)
// starts: off the surface along the geometric normal on that side (pbrt's OffsetRayOrigin). A
// mesh's shading normal can lean past its face; the offset must not.
vec3r spawnOrigin(Surface surf, vec3r side) {
#if VKM_HAS_MESH
  vec3r g = dot(surf.geometric, side) < R(0.0) ? -surf.geometric : surf.geometric;
#else
  vec3r g = side;  // callers pass the facing normal or its opposite: without meshes, the geometric one
#endif
  return surf.position + surfaceOffset(surf) * g;
}

#endif
