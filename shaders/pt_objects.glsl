// The spec's objects in the projected-tetrahedra fragments (pt.frag compiled
// with VKVR_OBJECTS; docs/pt.md, "Objects"): the opaque meshes, drawn first
// (opaque_mesh.frag), left per pixel the ray parameter of the nearest hit,
// and each tet's segment stops there; the isosurfaces of the projected field
// are crossed within the segment, where its linear scalar equals the
// isovalue, and composited there as the exact integrator does. Only the
// general pipeline crosses them: vk/pt/pt_renderer.cpp sends every tet whose
// corner scalars may reach an isovalue there, so the simple-tet shader holds
// none of the crossing code (lavapipe would run it in every fragment).
#ifndef VKVR_SIMPLE_TETS
#ifndef VKVR_SHADED
#define VKVR_LIGHTING_BINDING 7
#include "shading.glsl"
#endif
#endif

// The nearest opaque hit's ray parameter per pixel (3e38 where none).
layout(set = 1, binding = 0, r32f) uniform readonly image2D opaqueHit;
#ifndef VKVR_SIMPLE_TETS
// The isosurfaces crossed here: texel 0 holds their number (so does
// kCrossedIsosurfaces, which prunes the crossing code where it is 0);
// isosurface i has (value, opacity, 1 where shaded, 0) at 1 + 2i and its
// colour at 2 + 2i.
layout(set = 1, binding = 1) uniform samplerBuffer isoTable;
layout(constant_id = 13) const int kCrossedIsosurfaces = 0;
const int kMaxIsosurfaces = 4;  // vk/pt/object_pass.cpp refuses more

layout(location = 20) flat in vec4 tetIso;  // pt.vert: -grad s/|grad s| of the tet, its isosurfaces (bits, as a float)

void pixelRay(out vec3 o, out vec3 d);  // pt.frag
#endif
// objects=depth_test: a fragment whose segment starts behind the hit is
// dropped, the others keep their whole segment (VTK's choice).
layout(constant_id = 12) const int kObjectsDepthTest = 0;

float segmentStart;  // the fragment's t0
bool segmentCut = false;  // its back end is the opaque hit, not the tet's face

// Clips the segment [t0, t1] at the opaque hit; false where nothing is left
// to draw (depth_test: where the segment starts behind the hit).
bool clipToOpaque(float t0, inout float t1) {
  segmentStart = t0;
  float hit = imageLoad(opaqueHit, ivec2(gl_FragCoord.xy)).x;
  if (kObjectsDepthTest != 0) return t0 < hit;
  segmentCut = hit < t1;
  t1 = min(t1, hit);
  return true;
}

// The segment (tf=post: scalars vf.x at the front, vb.x at the back) with
// the crossings of its isosurfaces: split at each, where s = v (a crossing
// at the back end counts, as in the exact integrator: in the tet the ray
// leaves), and each composited there, I := alpha c' + (1 - alpha) I, back
// to front. The pieces, the whole segment where nothing crosses, go through
// one call of integrateSegment (lavapipe inlines it at every call and runs
// each copy in every fragment).
#ifndef VKVR_SIMPLE_TETS
vec4 isosurfaceSegment(float L, vec4 vf, vec4 vb) {
  uint mask = uint(tetIso.w);
  int n = mask == 0u ? 0 : kCrossedIsosurfaces;
  float at[kMaxIsosurfaces];  // fraction of the segment from the front, ascending
  int which[kMaxIsosurfaces];
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (((mask >> uint(i)) & 1u) == 0u) continue;
    float v = texelFetch(isoTable, 1 + 2 * i).x;
    float a = vf.x - v, b = vb.x - v;
    float u;
    if ((a < 0.0 && b > 0.0) || (a > 0.0 && b < 0.0)) u = a / (a - b);
    else if (b == 0.0 && a != 0.0 && !segmentCut) u = 1.0;
    else continue;
    int k = m++;  // insertion: ties keep the earlier object in front
    for (; k > 0 && at[k - 1] > u; --k) {
      at[k] = at[k - 1];
      which[k] = which[k - 1];
    }
    at[k] = u;
    which[k] = i;
  }
  vec4 acc = vec4(0.0, 0.0, 0.0, 1.0);
  float hi = 1.0;
  for (int k = m; k >= 0; --k) {
    float lo = k > 0 ? at[k - 1] : 0.0;
    acc = over(integrateSegment(L * (hi - lo), k > 0 ? mix(vf, vb, lo) : vf, hi < 1.0 ? mix(vf, vb, hi) : vb,
                                (flags & kFlagSplits) != 0u, false),
               acc);
    if (k == 0) break;
    int i = which[k - 1];
    vec4 iso = texelFetch(isoTable, 1 + 2 * i);
    vec3 c = texelFetch(isoTable, 2 + 2 * i).rgb;
    if (iso.z != 0.0 && dot(tetIso.xyz, tetIso.xyz) > 0.0) {
      vec3 o, d;
      pixelRay(o, d);
      vec3 D, S;
      lightFactors(tetIso.xyz, o + (segmentStart + lo * L) * d, -d, D, S);
      c = c * D + S;
    }
    acc = over(vec4(iso.y * c, 1.0 - iso.y), acc);
    hi = lo;
  }
  return acc;
}
#endif
