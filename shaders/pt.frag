#version 450
// Integrates the ray segment of one tetrahedron per fragment and outputs
// vec4(emitted, transmittance) for back-to-front blending
// (dst = src + src.a * dst; alpha holds the transmittance product). Compiled
// twice (shaders/CMakeLists.txt): as is for the general pipeline, and with
// VKVR_SIMPLE_TETS for the simple tets (pt_common.glsl's kSimpleTets), each
// holding only its own path; with VKVR_OBJECTS (the spec has objects) it
// also stops at the opaque hit and (the general one) crosses the
// isosurfaces (pt_objects.glsl).
#extension GL_GOOGLE_include_directive : require
#include "pt_common.glsl"

layout(location = 0) smooth in vec4 frontS;
layout(location = 1) smooth in vec4 backS;
layout(location = 2) noperspective in vec4 frontN;
layout(location = 3) noperspective in vec4 backN;
layout(location = 4) noperspective in float thicknessN;
layout(location = 6) flat in vec4 tetMisc;  // corner scalar range, breakpoint s*, flags (bits)
layout(location = 7) flat in vec4 belowValue;  // kAffineRegions: the table's lines around breakpoint
layout(location = 8) flat in vec4 belowSlope;
layout(location = 9) flat in vec4 aboveValue;
layout(location = 10) flat in vec4 aboveSlope;
layout(location = 12) flat in vec4 rayA;  // pt_common.glsl's Tet.ray[0..4]
layout(location = 13) flat in vec4 rayB;
layout(location = 14) flat in vec4 rayC;
layout(location = 15) flat in vec4 rayD;
layout(location = 16) flat in vec4 rayE;
layout(location = 17) flat in vec4 tetS;
#ifdef VKVR_SHADED
layout(location = 18) flat in vec4 tetNormal;  // the tet's unit normal -grad s/|grad s|; w = 0: unshaded
layout(location = 19) flat in vec4 tetCentroid;  // point_light=centroid: the tet is lit from there
#endif

uint flags;
float breakpoint;

// 1 for the faces where a ray lying in the face belongs to the neighbour.
uvec4 notOurs() { return (uvec4(flags >> kFaceTieShift) >> uvec4(0u, 1u, 2u, 3u)) & 1u; }

#ifdef VKVR_OBJECTS
#include "pt_objects.glsl"
#endif

layout(location = 0) out vec4 outColor;

// Where this pixel's sample point lies on the view plane (window coordinates).
vec2 viewPlanePoint() {
  vec2 px = gl_FragCoord.xy - cam.viewport.zw;
  return vec2(cam.window.x + px.x * (cam.window.y - cam.window.x) / cam.viewport.x,
              cam.window.w - px.y * (cam.window.w - cam.window.z) / cam.viewport.y);
}

// This pixel's ray, relative to the eye: origin o and unit direction d (the
// CPU integrator's Camera rays).
void pixelRay(out vec3 o, out vec3 d) {
  vec2 xy = viewPlanePoint();
  if (kPerspective != 0) {
    o = vec3(0.0);
    d = normalize(-cam.depthRange.z * cam.w.xyz + xy.x * cam.u.xyz + xy.y * cam.v.xyz);
  } else {
    o = xy.x * cam.u.xyz + xy.y * cam.v.xyz;
    d = -cam.w.xyz;
  }
}

// The exact front and back of the tet along this pixel's ray, clipped to
// [near, far]: where the ray enters and leaves the tet through its four face
// planes. Returns false when the ray misses.
bool reconstruct(out float L, out vec4 vf, out vec4 vb) {
  float near = cam.depthRange.x, far = cam.depthRange.y;
  if (kOrthographicRays) {
    vec2 px = gl_FragCoord.xy;
    vec4 crossing = rayA * px.x + rayB * px.y + rayC;  // depths where the ray crosses the faces
    uvec4 kind = (uvec4(flags >> kFaceKindShift) >> uvec4(0u, 2u, 4u, 6u)) & 3u;  // Tet.ray[3]
    // Faces parallel to the rays: crossing holds the face plane's value; the
    // ray is outside where it is negative, and where it is 0 unless the tie is
    // ours (kFaceTieShift).
    uvec4 parallel = uvec4(equal(kind, uvec4(2u)));
    uvec4 outside = uvec4(lessThan(crossing, vec4(0.0))) | (uvec4(equal(crossing, vec4(0.0))) & notOurs());
    if (any(notEqual(parallel & outside, uvec4(0u)))) return false;
    vec4 entry = mix(vec4(-3e38), crossing, equal(kind, uvec4(1u)));
    vec4 exit = mix(vec4(3e38), crossing, equal(kind, uvec4(0u)));
    float t0 = max(near, max(max(entry.x, entry.y), max(entry.z, entry.w)));
    float t1 = min(far, min(min(exit.x, exit.y), min(exit.z, exit.w)));
#ifdef VKVR_OBJECTS
    if (!clipToOpaque(t0, t1)) return false;
#endif
    if (!(t1 > t0)) return false;
    L = t1 - t0;
    // Clamped to the corner scalars, as a barycentric interpolation is: in a
    // sliver the plane's float rounding would reach far beyond them.
    float s = dot(rayE.xyz, vec3(px, 1.0));
    vf = vec4(clamp(s + rayE.w * t0, tetMisc.x, tetMisc.y), 0.0, 0.0, 0.0);
    vb = vec4(clamp(s + rayE.w * t1, tetMisc.x, tetMisc.y), 0.0, 0.0, 0.0);
    return true;
  }
  if (kPerspectiveRays) {
    // Along t D, D the pixel's unnormalised direction (pt_common.glsl's
    // Tet.ray): face k's plane is rayD[k] + t nD[k], crossed at -rayD / nD;
    // a face with nD = 0 is parallel to the ray, which is outside where the
    // plane is negative at the eye, or 0 there unless the tie is ours.
    vec2 px = gl_FragCoord.xy;
    vec4 nD = rayA * px.x + rayB * px.y + rayC;
    vec4 crossing = -rayD / nD;
    uvec4 outside = uvec4(lessThan(rayD, vec4(0.0))) | (uvec4(equal(rayD, vec4(0.0))) & notOurs());
    if (any(notEqual(uvec4(equal(nD, vec4(0.0))) & outside, uvec4(0u)))) return false;
    vec4 entry = mix(vec4(-3e38), crossing, greaterThan(nD, vec4(0.0)));
    vec4 exit = mix(vec4(3e38), crossing, lessThan(nD, vec4(0.0)));
    float f = cam.depthRange.z;  // the depth per unit of t
    float tD0 = max(near / f, max(max(entry.x, entry.y), max(entry.z, entry.w)));
    float tD1 = min(far / f, min(min(exit.x, exit.y), min(exit.z, exit.w)));
    float len = length(vec3(f, viewPlanePoint()));  // |D|
    float t0 = tD0 * len, t1 = tD1 * len;  // distances from the eye
#ifdef VKVR_OBJECTS
    if (!clipToOpaque(t0, t1)) return false;
    tD1 = t1 / len;
#endif
    if (!(t1 > t0)) return false;
    L = t1 - t0;
    float sD = dot(rayE.xyz, vec3(px, 1.0));  // ds/dt
    vf = vec4(clamp(rayE.w + sD * tD0, tetMisc.x, tetMisc.y), 0.0, 0.0, 0.0);
    vb = vec4(clamp(rayE.w + sD * tD1, tetMisc.x, tetMisc.y), 0.0, 0.0, 0.0);
    return true;
  }
  vec3 o, d;
  pixelRay(o, d);
  float depthPerT = dot(d, -cam.w.xyz);
  float t0 = near / depthPerT, t1 = far / depthPerT;
  vec4 planes[4] = vec4[](rayA, rayB, rayC, rayD);
  vec4 alpha, beta;  // P_k(o + t d) = alpha_k + beta_k t
  for (int k = 0; k < 4; ++k) {
    alpha[k] = dot(planes[k].xyz, o) + planes[k].w;
    beta[k] = dot(planes[k].xyz, d);
  }
  uvec4 theirs = notOurs();
  for (int k = 0; k < 4; ++k) {
    if (beta[k] > 0.0) t0 = max(t0, -alpha[k] / beta[k]);
    else if (beta[k] < 0.0) t1 = min(t1, -alpha[k] / beta[k]);
    else if (alpha[k] < 0.0 || (alpha[k] == 0.0 && theirs[k] != 0u)) return false;
  }
#ifdef VKVR_OBJECTS
  if (!clipToOpaque(t0, t1)) return false;
#endif
  if (!(t1 > t0)) return false;
  L = t1 - t0;
  // Barycentric coordinates at both ends; in a sliver, rounding can leave
  // none positive, and then the corners count alike.
  vec4 lf = max(alpha + beta * t0, 0.0) * rayE, lb = max(alpha + beta * t1, 0.0) * rayE;
  float sumF = lf.x + lf.y + lf.z + lf.w, sumB = lb.x + lb.y + lb.z + lb.w;
  lf = sumF > 0.0 ? lf / sumF : vec4(0.25);
  lb = sumB > 0.0 ? lb / sumB : vec4(0.25);
  if (kTfPre != 0) {
    vf = vb = vec4(0.0);
    for (int k = 0; k < 4; ++k) {
      vec4 c = tfLookup(tetS[k]);
      vf += lf[k] * c;
      vb += lb[k] * c;
    }
  } else {
    vf = vec4(dot(lf, tetS), 0.0, 0.0, 0.0);
    vb = vec4(dot(lb, tetS), 0.0, 0.0, 0.0);
  }
  return true;
}

#ifdef VKVR_SIMPLE_TETS
vec4 line(float s, bool above) {
  return above ? aboveValue + (s - breakpoint) * aboveSlope : belowValue + (s - breakpoint) * belowSlope;
}

// A piece whose ends carry colour and tau (a region's line, or tf=pre):
// vec4(emitted, transmittance); average makes both ends their mean.
vec4 colouredPiece(float L, vec4 front, vec4 back) {
  if (!(L > 0.0)) return vec4(0.0, 0.0, 0.0, 1.0);
  if (kIntegration == 3) front = back = 0.5 * (front + back);
  return piece(L, front.a, back.a, front.rgb, back.rgb);
}

// The segment integrated from the back in pieces, each ending
// where the ray crosses the tet's breakpoint (tf=post: on the lines of the
// table, no lookups) or at the next of the tet's equal parts (kPartsShift).
// A do-while: lavapipe runs another iteration only while one of the fragments
// it shades together needs it, so where no fragment crosses the breakpoint a
// thin tet costs one piece. average keeps one homogeneous piece made from the
// segment's two ends (its parts compose to the same).
vec4 simpleSegment(float L, vec4 vf, vec4 vb) {
  int parts = int((flags >> kPartsShift) & 3u) + 1;
  float sf = vf.x, sb = vb.x;
  bool crosses = kAffineRegions && kIntegration != 3 && (flags & kFlagBreakpoint) != 0u &&
                 (sf - breakpoint) * (sb - breakpoint) < 0.0;
  // The front piece's region: past the breakpoint, or (tfRegion's choice) the middle's.
  bool frontAbove = crosses ? sf > breakpoint : 0.5 * (sf + sb) >= breakpoint;
  float uCross = crosses ? (breakpoint - sb) / (sf - sb) : 0.0;  // from the back
  if (kAffineRegions && kIntegration == 3) {
    vf = line(sf, sf >= breakpoint);
    vb = line(sb, sb >= breakpoint);
  }
  vec4 acc = vec4(0.0, 0.0, 0.0, 1.0);
  float u = 0.0, s0 = sb;
  vec4 back = vb;
  int k = 1;
  do {
    float grid = float(k) / float(parts);
    bool atCross = uCross > u && uCross < grid;
    float hi = atCross ? uCross : grid;
    float s1 = atCross ? breakpoint : hi >= 1.0 ? sf : sb + (sf - sb) * hi;
    vec4 front;
    if (kIntegration == 3) {  // average: every part from the segment's two ends
      front = vf;
      back = vb;
    } else if (kAffineRegions) {  // tf=post: the piece's region's line
      bool above = u < uCross ? !frontAbove : frontAbove;
      vec4 value = above ? aboveValue : belowValue, slope = above ? aboveSlope : belowSlope;  // one line, both ends
      front = value + (s1 - breakpoint) * slope;
      back = value + (s0 - breakpoint) * slope;
    } else {  // tf=pre: colours linear along the ray, the back the last piece's front
      front = hi >= 1.0 ? vf : vb + (vf - vb) * hi;
    }
    acc = over(colouredPiece(L * (hi - u), front, back), acc);
    k += atCross ? 0 : 1;
    u = hi;
    s0 = s1;
    back = front;
  } while (k <= parts);
  return acc;
}
#endif

void main() {
  flags = floatBitsToUint(tetMisc.w);
  breakpoint = tetMisc.z;
  bool clipped = kSimpleTets == 0 && (flags & kFlagClipped) != 0u;
#ifdef VKVR_SHADED
  // Directional lights and the headlight: the factors depend on the normal
  // and the view direction only, both constant along the segment; a point
  // light (point_light=centroid) shines from one direction per tet, from its
  // centroid.
  if (tetNormal.w != 0.0) {
    vec3 o, d;
    pixelRay(o, d);
    lightFactors(tetNormal.xyz, tetCentroid.xyz, -d, shadeD, shadeS);
  }
#endif
  if (kIntegration == 4 && !clipped) {
    vec4 g = kInterpScreen != 0 ? frontN : frontS;  // rgb emitted, alpha
    outColor = vec4(g.rgb, 1.0 - g.a);
#ifdef VKVR_SHADED
    outColor = shadeIntegrated(outColor);
#endif
    return;
  }
  float L;
  vec4 vf, vb;
  if (kInterpScreen == 0 || clipped) {
    if (!reconstruct(L, vf, vb)) discard;
  } else {
    L = thicknessN;
    vf = frontN;
    vb = backN;
  }
#if defined(VKVR_SIMPLE_TETS)
  outColor = simpleSegment(L, vf, vb);  // with objects too: no isosurface crosses a simple tet (pt_objects.glsl)
#elif defined(VKVR_OBJECTS)
  outColor = isosurfaceSegment(L, vf, vb);
#else
  // Gouraud on a clipped tet: the average of its exact segment (integrateSegment).
  outColor = integrateSegment(L, vf, vb, (flags & kFlagSplits) != 0u, false);
#endif
}
