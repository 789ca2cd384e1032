#version 450
// Pulls the vertices tet_project.comp wrote and passes their values both
// perspective-correct and screen-linear; pt.frag uses the pair the
// interp setting asks for.
#extension GL_GOOGLE_include_directive : require
#include "pt_common.glsl"

layout(std430, set = 0, binding = 2) readonly buffer Vertices { PtVertex verts[]; };

layout(location = 0) smooth out vec4 frontS;
layout(location = 1) smooth out vec4 backS;
layout(location = 2) noperspective out vec4 frontN;
layout(location = 3) noperspective out vec4 backN;
layout(location = 4) noperspective out float thicknessN;
layout(location = 6) flat out uint flags;
layout(location = 7) flat out vec4 belowValue;
layout(location = 8) flat out vec4 belowSlope;
layout(location = 9) flat out vec4 aboveValue;
layout(location = 10) flat out vec4 aboveSlope;
layout(location = 11) flat out float breakpoint;
layout(location = 12) flat out vec4 tetRay[5];  // loaded per vertex, not gathered per fragment
layout(location = 17) flat out vec4 tetS;  // corner scalars

void main() {
  PtVertex v = verts[gl_VertexIndex];
  gl_Position = v.pos;
  frontS = frontN = v.front;
  backS = backN = v.back;
  thicknessN = v.misc.x;
  flags = floatBitsToUint(v.misc.z);
  TetLines l = lines[uint(gl_VertexIndex) / kSlots];
  belowValue = l.belowValue;
  belowSlope = l.belowSlope;
  aboveValue = l.aboveValue;
  aboveSlope = l.aboveSlope;
  breakpoint = v.misc.w;
  Tet t = tets[floatBitsToUint(v.misc.y)];
  tetRay = t.ray;
  tetS = vec4(t.p[0].w, t.p[1].w, t.p[2].w, t.p[3].w);
}
