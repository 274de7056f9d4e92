// What a light delivers to a surface point: direction towards it, distance along that direction
// (for shadow rays) and the radiance factor I_l * f_att.
#ifndef VKM_LIGHTS_GLSL
#define VKM_LIGHTS_GLSL

struct LightSample {
  vec3r toLight;     // unit direction from the point towards the light
  real distance;     // to the light along toLight; VKM_REAL_MAX for distant lights
  vec3r radiance;    // I_l times the attenuation
};

#if VKM_HAS_POINT_LIGHT || VKM_HAS_SPOT_LIGHT
// 1 / (a0 + a1 d + a2 d^2); the scene loader guarantees the polynomial is positive for d >= 0.
real radialAttenuation(vec4r a, real d) { return R(1.0) / (a.x + d * (a.y + d * a.z)); }

LightSample samplePointLight(Light light, vec3r p, vec3r n) {
  LightSample ls;
  vec3r offset = vec3r(light.position.xyz) - p;
  ls.distance = length(offset);
  // A light touching the surface: the direction is undefined, take the limit along the normal.
  ls.toLight = ls.distance > R(0.0) ? offset / ls.distance : n;
  ls.radiance = vec3r(light.intensity.xyz) * radialAttenuation(vec4r(light.attenuation), ls.distance);
  return ls;
}
#endif

#if VKM_HAS_SPOT_LIGHT
// A point light times f_ang = cos^a(phi) inside the cone (phi <= theta_l), 0 outside; phi is the
// angle between the spot axis and the direction from the light to the point.
LightSample sampleSpotLight(Light light, vec3r p, vec3r n) {
  LightSample ls = samplePointLight(light, p, n);
  real cosPhi = dot(vec3r(light.direction.xyz), -ls.toLight);
  real cosTheta = real(light.cone.x);
  ls.radiance *= cosPhi >= cosTheta ? powr(max(cosPhi, R(0.0)), real(light.cone.y)) : R(0.0);
  return ls;
}
#endif

#if VKM_HAS_DIRECTIONAL_LIGHT
LightSample sampleDirectionalLight(Light light) {
  return LightSample(-vec3r(light.direction.xyz), VKM_REAL_MAX, vec3r(light.intensity.xyz));
}
#endif

LightSample sampleLight(Light light, vec3r p, vec3r n) {
  // Only the kinds the scene has are compiled; with one kind there is no branch at all.
#if VKM_HAS_SPOT_LIGHT
#if VKM_HAS_POINT_LIGHT || VKM_HAS_DIRECTIONAL_LIGHT
  if (light.kind == VKM_LIGHT_SPOT)
#endif
    return sampleSpotLight(light, p, n);
#endif
#if VKM_HAS_DIRECTIONAL_LIGHT
#if VKM_HAS_POINT_LIGHT
  if (light.kind == VKM_LIGHT_DIRECTIONAL)
#endif
    return sampleDirectionalLight(light);
#endif
#if VKM_HAS_POINT_LIGHT
  return samplePointLight(light, p, n);
#endif
  return LightSample(n, R(0.0), vec3r(0));
}

#endif
