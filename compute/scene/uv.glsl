// Texture coordinates of every analytic primitive, in the record's own space. Computed in float
// (GLSL has no double atan/acos; texture lookups need no more).
//   sphere    u = longitude / 2pi, v = colatitude / pi (poles at v = 0 and 1)
//   plane     world distances along a tangent frame of the normal (u along x for a floor)
//   disk      the disk mapped onto [0, 1]^2
//   box       per face, the two face coordinates mapped onto [0, 1]
//   cylinder  u = angle around the axis / 2pi, v = height / length; caps like disks
//   cone      the same as the cylinder
#ifndef VKM_UV_GLSL
#define VKM_UV_GLSL

const float kInvTwoPi = 0.15915494309189535;

// A unit tangent frame (t1, t2) of a unit normal: a floor (normal +y) gets t1 = +x, t2 = +z.
void tangentFrame(vec3 n, out vec3 t1, out vec3 t2) {
  vec3 helper = abs(n.z) < 0.999 ? vec3(0, 0, 1) : vec3(1, 0, 0);
  t1 = normalize(cross(n, helper));
  if (abs(n.z) < 0.999 && abs(n.y) > 0.999) t1 = vec3(sign(n.y), 0, 0);
  t2 = cross(t1, n);
}

vec2 polarUV(vec3 rel, vec3 axis, real height) {
  vec3 t1, t2;
  tangentFrame(axis, t1, t2);
  return vec2(atan(dot(rel, t2), dot(rel, t1)) * kInvTwoPi + 0.5, dot(rel, axis) / float(height));
}

// Also returns how many uv units one world unit spans (the larger of u and v), for mip selection.
vec2 primitiveUV(uvec2 prim, vec3r pr, vec3r nr, out float density) {
  vec3 p = vec3(pr), n = vec3(nr);
  density = 1.0;
  switch (prim.x) {
#if VKM_HAS_SPHERE
    case VKM_PRIM_SPHERE: {
      vec4 s = vec4(spheres[prim.y].centerRadius);
      vec3 d = (p - s.xyz) / s.w;
      density = 1.0 / (3.14159265 * s.w);
      return vec2(atan(d.z, d.x) * kInvTwoPi + 0.5, acos(clamp(d.y, -1.0, 1.0)) * (2.0 * kInvTwoPi));
    }
#endif
#if VKM_HAS_PLANE
    case VKM_PRIM_PLANE: {
      vec3 t1, t2;
      tangentFrame(vec3(planes[prim.y].normalOffset.xyz), t1, t2);
      return vec2(dot(p, t1), dot(p, t2)) + vec2(planes[prim.y].uvOrigin.xy);
    }
#endif
#if VKM_HAS_DISK
    case VKM_PRIM_DISK: {
      vec4 c = vec4(disks[prim.y].centerRadius);
      vec3 t1, t2;
      tangentFrame(vec3(disks[prim.y].normal.xyz), t1, t2);
      density = 1.0 / (2.0 * c.w);
      return vec2(dot(p - c.xyz, t1), dot(p - c.xyz, t2)) / (2.0 * c.w) + 0.5;
    }
#endif
#if VKM_HAS_BOX
    case VKM_PRIM_BOX: {
      vec3 lo = vec3(boxes[prim.y].boxMin.xyz), hi = vec3(boxes[prim.y].boxMax.xyz);
      vec3 q = (p - lo) / (hi - lo);
      density = 1.0 / min(hi.x - lo.x, min(hi.y - lo.y, hi.z - lo.z));
      vec3 a = abs(n);
      if (a.x >= a.y && a.x >= a.z) return q.zy;
      if (a.y >= a.z) return q.xz;
      return q.xy;
    }
#endif
#if VKM_HAS_CYLINDER
    case VKM_PRIM_CYLINDER: {
      Cylinder c = cylinders[prim.y];
      density = max(kInvTwoPi / float(c.baseRadius.w), 1.0 / float(c.axisHeight.w));
      return polarUV(p - vec3(c.baseRadius.xyz), vec3(c.axisHeight.xyz), real(c.axisHeight.w));
    }
#endif
#if VKM_HAS_CONE
    case VKM_PRIM_CONE: {
      Cone c = cones[prim.y];
      density = max(kInvTwoPi / float(max(c.baseRadius.w, c.topRadius.x)), 1.0 / float(c.axisHeight.w));
      return polarUV(p - vec3(c.baseRadius.xyz), vec3(c.axisHeight.xyz), real(c.axisHeight.w));
    }
#endif
    default: return vec2(0);
  }
}

#endif
