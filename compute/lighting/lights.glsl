// What a light delivers to a surface point: direction towards it, distance along that direction
// (for shadow rays) and the radiance factor I_l * f_att.
#ifndef VKM_LIGHTS_GLSL
#define VKM_LIGHTS_GLSL

struct LightSample {
  vec3r toLight;     // unit direction from the point towards the light
  real distance;     // to the light along toLight; VKM_REAL_MAX for distant lights
  vec3r radiance;    // I_l times the attenuation
  vec3r position;    // where the (point) source is: the shadow segment ends there
};

#if VKM_HAS_POINT_LIGHT || VKM_HAS_SPOT_LIGHT || VKM_HAS_WARN_LIGHT
// 1 / (a0 + a1 d + a2 d^2); the scene loader guarantees the polynomial is positive for d >= 0.
real radialAttenuation(vec4r a, real d) { return R(1.0) / (a.x + d * (a.y + d * a.z)); }

// A point source at q with intensity I, seen from p.
LightSample samplePointSource(vec3r q, vec3r intensity, vec4r attenuation, vec3r p, vec3r n) {
  LightSample ls;
  ls.position = q;
  vec3r offset = q - p;
  ls.distance = length(offset);
  // A light touching the surface: the direction is undefined, take the limit along the normal.
  ls.toLight = ls.distance > R(0.0) ? offset / ls.distance : n;
  ls.radiance = intensity * radialAttenuation(attenuation, ls.distance);
  return ls;
}

LightSample samplePointLight(Light light, vec3r p, vec3r n) {
  return samplePointSource(vec3r(light.position.xyz), vec3r(light.intensity.xyz), vec4r(light.attenuation), p, n);
}
#endif

#if VKM_HAS_SPOT_LIGHT || VKM_HAS_WARN_LIGHT
// Whether the direction from the light to a point (-toLight) lies within the cone of half-angle
// theta about `axis`: sin^2(phi) = |axis x toLight|^2 against sin^2(theta) (cone.w, from double
// on the host), which keeps its precision at tiny angles where cos(theta) rounds to 1.
bool insideCone(Light light, vec3r axis, vec3r toLight, real cosPhi) {
  vec3r c = cross(axis, toLight);
  return cosPhi >= R(0.0) && dot(c, c) <= real(light.cone.w);
}
#endif

#if VKM_HAS_SPOT_LIGHT
// A point light times f_ang = cos^a(phi) inside the cone (phi <= theta_l), 0 outside; phi is the
// angle between the spot axis and the direction from the light to the point.
LightSample sampleSpotLight(Light light, vec3r p, vec3r n) {
  LightSample ls = samplePointLight(light, p, n);
  vec3r axis = vec3r(light.direction.xyz);
  real cosPhi = dot(axis, -ls.toLight);
  ls.radiance *= insideCone(light, axis, ls.toLight, cosPhi) ? powr(max(cosPhi, R(0.0)), real(light.cone.y)) : R(0.0);
  return ls;
}
#endif

#if VKM_HAS_DIRECTIONAL_LIGHT
LightSample sampleDirectionalLight(Light light) {
  return LightSample(-vec3r(light.direction.xyz), VKM_REAL_MAX, vec3r(light.intensity.xyz), vec3r(0));
}
#endif

#if VKM_HAS_WARN_LIGHT
// Point (i, j) of a Warn light's grid: a point source at the centre of cell (i, j) of the emitter
// rectangle, with Warn's cos^p(phi) about the emitter axis, the optional cone cut-off, and flaps:
// the point being lit must lie within [flapMin, flapMax] in the light's frame (x along the
// emitter's width, y its height, z its axis, origin its centre), else it gets nothing.
LightSample sampleWarnPoint(Light light, uint i, uint j, vec3r p, vec3r n) {
  vec3r centre = vec3r(light.position.xyz), axis = vec3r(light.direction.xyz);
  vec3r u = vec3r(light.extentU.xyz), v = vec3r(light.extentV.xyz);
  real su = (R(2.0) * real(i) + R(1.0)) / real(light.gridX) - R(1.0);
  real sv = (R(2.0) * real(j) + R(1.0)) / real(light.gridY) - R(1.0);
  LightSample ls = samplePointSource(centre + su * u + sv * v, vec3r(light.intensity.xyz), vec4r(light.attenuation), p, n);
  real cosPhi = dot(axis, -ls.toLight);
  real falloff = cosPhi > R(0.0) && insideCone(light, axis, ls.toLight, cosPhi) ? powr(cosPhi, real(light.cone.y)) : R(0.0);
  vec3r rel = p - centre;
  vec3r local = vec3r(dot(rel, normalize(u)), dot(rel, normalize(v)), dot(rel, axis));
  if (any(lessThan(local, vec3r(light.flapMin.xyz))) || any(greaterThan(local, vec3r(light.flapMax.xyz)))) falloff = R(0.0);
  ls.radiance *= falloff;
  return ls;
}
#endif

// A point, directional or spot light (Warn lights are sampled point by point: sampleWarnPoint).
// Only the kinds the scene has are compiled.
LightSample sampleLight(Light light, vec3r p, vec3r n) {
  switch (light.kind) {
#if VKM_HAS_POINT_LIGHT
    case VKM_LIGHT_POINT: return samplePointLight(light, p, n);
#endif
#if VKM_HAS_DIRECTIONAL_LIGHT
    case VKM_LIGHT_DIRECTIONAL: return sampleDirectionalLight(light);
#endif
#if VKM_HAS_SPOT_LIGHT
    case VKM_LIGHT_SPOT: return sampleSpotLight(light, p, n);
#endif
    default: return LightSample(n, R(0.0), vec3r(0), vec3r(0));
  }
}

#endif
