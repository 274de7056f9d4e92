// Every analytic kind's geometry (the functions primitive_kinds.h lists), one file a kind.
#ifndef VKM_KINDS_GLSL
#define VKM_KINDS_GLSL
#include "sphere.glsl"
#include "plane.glsl"
#include "box.glsl"
#include "disk.glsl"
#include "cylinder.glsl"
#include "cone.glsl"
#include "capsule.glsl"
#endif
