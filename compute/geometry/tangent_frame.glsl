// Tangent frames and polar coordinates for the primitives' texture coordinates (their kindUv),
// in float: GLSL has no double atan or acos, and texture lookups need no more.
#ifndef VKM_TANGENT_FRAME_GLSL
#define VKM_TANGENT_FRAME_GLSL

const float kInvTwoPi = 0.15915494309189535;

// A unit tangent frame (t1, t2) of a unit normal: a floor (normal +y) gets t1 = +x, t2 = +z.
void tangentFrame(vec3 n, out vec3 t1, out vec3 t2) {
  vec3 helper = abs(n.z) < 0.999 ? vec3(0, 0, 1) : vec3(1, 0, 0);
  t1 = normalize(cross(n, helper));
  if (abs(n.z) < 0.999 && abs(n.y) > 0.999) t1 = vec3(sign(n.y), 0, 0);
  t2 = cross(t1, n);
}

// u: the angle around `axis` / 2 pi, v: the height along it / `height`.
vec2 polarUV(vec3 rel, vec3 axis, float height) {
  vec3 t1, t2;
  tangentFrame(axis, t1, t2);
  return vec2(atan(dot(rel, t2), dot(rel, t1)) * kInvTwoPi + 0.5, dot(rel, axis) / height);
}

#endif
