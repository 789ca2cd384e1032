#version 450
// Takes the vertices tet_project.comp wrote (as vertex attributes: lavapipe
// fetches those vectorised, a storage buffer lane by lane) and passes their
// values both perspective-correct and screen-linear; pt.frag uses the pair
// the interp setting asks for.
#extension GL_GOOGLE_include_directive : require
#include "pt_common.glsl"

// pt_common.glsl's Lines, four texels per tet, as tet_project.comp wrote them.
layout(set = 0, binding = 6) uniform samplerBuffer lineTexels;
// pt_common.glsl's PtVertex.
layout(location = 0) in vec4 vertexPos;
layout(location = 1) in vec4 vertexFront;
layout(location = 2) in vec4 vertexBack;
layout(location = 3) in vec4 vertexMisc;

layout(location = 0) smooth out vec4 frontS;
layout(location = 1) smooth out vec4 backS;
layout(location = 2) noperspective out vec4 frontN;
layout(location = 3) noperspective out vec4 backN;
layout(location = 4) noperspective out float thicknessN;
// The tet's corner scalar range, its breakpoint s* and its flags (bits).
layout(location = 6) flat out vec4 tetMisc;
layout(location = 7) flat out vec4 belowValue;
layout(location = 8) flat out vec4 belowSlope;
layout(location = 9) flat out vec4 aboveValue;
layout(location = 10) flat out vec4 aboveSlope;
// Tet.ray, loaded per vertex, not gathered per fragment; separate inputs, so
// that a pipeline that reads fewer sets fewer up.
layout(location = 12) flat out vec4 rayA;
layout(location = 13) flat out vec4 rayB;
layout(location = 14) flat out vec4 rayC;
layout(location = 15) flat out vec4 rayD;
layout(location = 16) flat out vec4 rayE;
layout(location = 17) flat out vec4 tetS;  // corner scalars
#ifdef VKVR_SHADED
// The lit pipelines (VKVR_SHADED): per tet its unit normal -grad s/|grad s|
// (w = 1), or 0 where it is unshaded (vk/pt/pt_renderer.cpp's tetNormals).
layout(set = 0, binding = 8) uniform samplerBuffer normalTexels;
layout(location = 18) flat out vec4 tetNormal;
// point_light=centroid: where the tet is lit from (relative to the eye, as
// the lighting table's point lights are).
layout(location = 19) flat out vec4 tetCentroid;
#endif
#ifdef VKVR_OBJECTS
// Specs with objects (pt_objects.glsl): per tet its isosurfaces' normal and
// which cross it (vk/pt/object_pass.cpp's tetIsosurfaces).
layout(set = 1, binding = 2) uniform samplerBuffer isoTexels;
layout(location = 20) flat out vec4 tetIso;
#endif

// Per component, whether the first nonzero of x, y, z is positive (pt_common.glsl's tie rule).
bvec4 firstPositive(vec4 x, vec4 y, vec4 z) {
  uvec4 xPos = uvec4(greaterThan(x, vec4(0.0))), xZero = uvec4(equal(x, vec4(0.0)));
  uvec4 yPos = uvec4(greaterThan(y, vec4(0.0))), yZero = uvec4(equal(y, vec4(0.0)));
  return bvec4(xPos | (xZero & (yPos | (yZero & uvec4(greaterThan(z, vec4(0.0)))))));
}

void main() {
  PtVertex v = PtVertex(vertexPos, vertexFront, vertexBack, vertexMisc);
  gl_Position = v.pos;
  frontS = frontN = kInterpolated ? v.front : vec4(0.0);
  backS = backN = kInterpolated ? v.back : vec4(0.0);
  thicknessN = kInterpolated ? v.misc.x : 0.0;
  // The flat values: only the provoking vertex's are used, so only it loads them.
  belowValue = belowSlope = aboveValue = aboveSlope = rayA = rayB = rayC = rayD = rayE = tetS = tetMisc = vec4(0.0);
#ifdef VKVR_SHADED
  tetNormal = tetCentroid = vec4(0.0);
#endif
#ifdef VKVR_OBJECTS
  tetIso = vec4(0.0);
#endif
  if (!isProvokingSlot(uint(gl_VertexIndex) % kSlots)) return;
#ifdef VKVR_OBJECTS
  tetIso = texelFetch(isoTexels, int(floatBitsToUint(v.misc.y)));
#endif
#ifdef VKVR_SHADED
  tetNormal = texelFetch(normalTexels, int(floatBitsToUint(v.misc.y)));
#endif
  int l = 4 * (gl_VertexIndex / int(kSlots));
  belowValue = texelFetch(lineTexels, l);
  belowSlope = texelFetch(lineTexels, l + 1);
  aboveValue = texelFetch(lineTexels, l + 2);
  aboveSlope = texelFetch(lineTexels, l + 3);
  Tet t = loadTet(floatBitsToUint(v.misc.y));
  rayA = t.ray[0];
  rayB = t.ray[1];
  rayC = t.ray[2];
  rayD = t.ray[3];
  rayE = t.ray[4];
  tetS = vec4(t.p[0].w, t.p[1].w, t.p[2].w, t.p[3].w);
#ifdef VKVR_SHADED
  tetCentroid = vec4(0.25 * (t.p[0].xyz + t.p[1].xyz + t.p[2].xyz + t.p[3].xyz), 0.0);
#endif
  uint flags = floatBitsToUint(v.misc.z);
  if (kOrthographicRays) {
    uvec4 kind = uvec4(t.ray[3]);
    flags |= (kind.x | kind.y << 2 | kind.z << 4 | kind.w << 6) << kFaceKindShift;
  }
  // pt_common.glsl's tie rule: the orthographic image gradients (Tet.ray[0..1]), n.D's
  // coefficients in perspective (Tet.ray[0..2]; negated in the neighbour as the
  // normal is), or the planes' normals.
  mat4 n = transpose(mat4(t.ray[0], t.ray[1], t.ray[2], t.ray[3]));  // rows: the normals' x, y, z components
  bvec4 ours = kOrthographicRays ? firstPositive(t.ray[0], t.ray[1], vec4(0.0))
             : kPerspectiveRays  ? firstPositive(t.ray[0], t.ray[1], t.ray[2])
                                 : firstPositive(n[0], n[1], n[2]);
  uvec4 theirs = uvec4(not(ours));
  flags |= (theirs.x | theirs.y << 1 | theirs.z << 2 | theirs.w << 3) << kFaceTieShift;
  tetMisc = vec4(min(min(tetS.x, tetS.y), min(tetS.z, tetS.w)), max(max(tetS.x, tetS.y), max(tetS.z, tetS.w)), v.misc.w,
                 uintBitsToFloat(flags));
}
