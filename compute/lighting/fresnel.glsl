// W(theta): the classic constant k_s, or k_s times a Fresnel reflectance at incidence cos(theta).
// Each formula is compiled only when a material of the scene uses it.
#ifndef VKM_FRESNEL_GLSL
#define VKM_FRESNEL_GLSL

// Schlick's approximation: F0 + (1 - F0) (1 - cos)^5.
vec3r fresnelSchlick(vec3r f0, real cosTheta) {
  real m = clamp(R(1.0) - cosTheta, R(0.0), R(1.0));
  real m2 = m * m;
  return f0 + (vec3r(1) - f0) * (m2 * m2 * m);
}

// Unpolarised reflectance of a dielectric boundary; eta = n_transmitted / n_incident, cosI >= 0.
// Total internal reflection gives 1.
real fresnelDielectric(real cosI, real eta) {
  cosI = clamp(cosI, R(0.0), R(1.0));
  real sin2T = (R(1.0) - cosI * cosI) / (eta * eta);
  if (sin2T >= R(1.0)) return R(1.0);
  real cosT = sqrt(R(1.0) - sin2T);
  real rs = (cosI - eta * cosT) / (cosI + eta * cosT);
  real rp = (eta * cosI - cosT) / (eta * cosI + cosT);
  return R(0.5) * (rs * rs + rp * rp);
}

// Unpolarised reflectance of a conductor of complex index n + i k seen from air, per channel
// (the exact Fresnel equations in the form of Lazanyi and Szirmay-Kalos, as in pbrt's FrComplex).
vec3r fresnelConductor(real cosI, vec3r n, vec3r k) {
  real c2 = clamp(cosI * cosI, R(0.0), R(1.0));
  real s2 = R(1.0) - c2;
  vec3r t0 = n * n - k * k - vec3r(s2);
  vec3r a2b2 = sqrt(t0 * t0 + R(4.0) * n * n * k * k);
  vec3r a = sqrt(max(R(0.5) * (a2b2 + t0), vec3r(0)));
  real c = sqrt(c2);
  vec3r t1 = a2b2 + vec3r(c2);
  vec3r t2 = R(2.0) * c * a;
  vec3r rs = (t1 - t2) / max(t1 + t2, vec3r(VKM_REAL_EPSILON));
  vec3r t3 = c2 * a2b2 + vec3r(s2 * s2);
  vec3r t4 = t2 * s2;
  vec3r rp = rs * (t3 - t4) / max(t3 + t4, vec3r(VKM_REAL_EPSILON));
  return R(0.5) * (rs + rp);
}

// The Fresnel reflectance of a material at incidence cos(theta); 1 for materials without one.
// `eta` is the ratio of indices across the boundary in the direction of travel.
vec3r fresnelOf(Material mat, real cosTheta, real eta) {
#if VKM_HAS_FRESNEL_SCHLICK
  if (mat.fresnel == VKM_FRESNEL_SCHLICK) return fresnelSchlick(vec3r(mat.fresnelF0.rgb), cosTheta);
#endif
#if VKM_HAS_FRESNEL_DIELECTRIC
  if (mat.fresnel == VKM_FRESNEL_DIELECTRIC) return vec3r(fresnelDielectric(cosTheta, eta));
#endif
#if VKM_HAS_FRESNEL_CONDUCTOR
  if (mat.fresnel == VKM_FRESNEL_CONDUCTOR)
    return fresnelConductor(cosTheta, vec3r(mat.conductorN.rgb), vec3r(mat.conductorK.rgb));
#endif
  return vec3r(1);
}

// W(theta) of the specular term for light arriving at incidence cos(theta) from outside.
vec3r specularW(Material mat, real cosTheta) {
  return real(mat.specularKs.w) * fresnelOf(mat, cosTheta, real(mat.optics.x));
}

#endif
