// Watertight ray-triangle intersection (Woop, Benthin and Wald 2013): the ray's dominant axis
// becomes z and a shear makes it the z axis, so the edge functions of two triangles sharing an edge
// are computed from the same numbers with opposite signs: a ray through a shared edge or vertex
// hits at least one of the triangles, never slips between them.
#ifndef VKM_MESH_TRIANGLE_GLSL
#define VKM_MESH_TRIANGLE_GLSL
#if VKM_HAS_MESH

struct WatertightRay {
  vec3r origin;
  vec3r direction;
  vec3r invDirection;  // for the box tests; zero components replaced by tiny ones
  vec3r originScaled;  // origin * invDirection: a box plane's t is one multiply-add
  // The shear as three vectors: x' = dot(p, px) = p[kx] - Sx p[kz], y' = p[ky] - Sy p[kz],
  // z' = Sz p[kz] (kz the dominant axis). The zero terms add exactly nothing, so every vertex is
  // transformed by the same arithmetic whichever triangle it belongs to (watertightness), with no
  // variable component indexing.
  vec3r px;
  vec3r py;
  vec3r pz;
};

WatertightRay watertightRay(vec3r origin, vec3r direction) {
  WatertightRay r;
  r.origin = origin;
  r.direction = direction;
  vec3r a = abs(direction);
  int kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  int kx = kz == 2 ? 0 : kz + 1;
  int ky = kx == 2 ? 0 : kx + 1;
  if (direction[kz] < R(0.0)) {  // keep the winding
    int t = kx;
    kx = ky;
    ky = t;
  }
  vec3r ex = vec3r(kx == 0 ? R(1.0) : R(0.0), kx == 1 ? R(1.0) : R(0.0), kx == 2 ? R(1.0) : R(0.0));
  vec3r ey = vec3r(ky == 0 ? R(1.0) : R(0.0), ky == 1 ? R(1.0) : R(0.0), ky == 2 ? R(1.0) : R(0.0));
  vec3r ez = vec3r(kz == 0 ? R(1.0) : R(0.0), kz == 1 ? R(1.0) : R(0.0), kz == 2 ? R(1.0) : R(0.0));
  real dz = dot(direction, ez);
  r.px = ex - (dot(direction, ex) / dz) * ez;
  r.py = ey - (dot(direction, ey) / dz) * ez;
  r.pz = (R(1.0) / dz) * ez;
  vec3r safe = direction;
  for (int i = 0; i < 3; ++i)
    if (a[i] < R(1e-30)) safe[i] = direction[i] < R(0.0) ? R(-1e-30) : R(1e-30);
  r.invDirection = R(1.0) / safe;
  r.originScaled = origin * r.invDirection;
  return r;
}

// True for a hit at t in (tMin, tMax); b1, b2 the weights of v1 and v2; `front` when the ray sees
// the counter-clockwise side.
bool intersectTriangle(WatertightRay r, vec3r v0, vec3r v1, vec3r v2, real tMin, real tMax, out real t,
                       out vec2r barycentric, out bool front) {
  vec3r a = v0 - r.origin, b = v1 - r.origin, c = v2 - r.origin;
  real ax = dot(a, r.px), ay = dot(a, r.py);
  real bx = dot(b, r.px), by = dot(b, r.py);
  real cx = dot(c, r.px), cy = dot(c, r.py);
  real u = cx * by - cy * bx;
  real v = ax * cy - ay * cx;
  real w = bx * ay - by * ax;
  t = R(0.0);
  barycentric = vec2r(0);
  front = false;
  if ((u < R(0.0) || v < R(0.0) || w < R(0.0)) && (u > R(0.0) || v > R(0.0) || w > R(0.0))) return false;
  real det = u + v + w;
  if (det == R(0.0)) return false;
  real az = dot(a, r.pz), bz = dot(b, r.pz), cz = dot(c, r.pz);
  real tScaled = u * az + v * bz + w * cz;
  if (det > R(0.0) ? (tScaled <= tMin * det || tScaled >= tMax * det) : (tScaled >= tMin * det || tScaled <= tMax * det))
    return false;
  real inv = R(1.0) / det;
  t = tScaled * inv;
  barycentric = vec2r(v, w) * inv;
  front = det > R(0.0);
  return true;
}

#endif
#endif
