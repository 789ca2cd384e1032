// Full pre-integration lookup (Roettger, Kraus & Ertl 2000), the GLSL twin of
// PreintegrationTable::lookup (renderer/optics/preintegration_table.h). With
// preint:N the integration table binding holds PreintegrationTable::packed():
// sMin, sMax, lengthMax, N, then N^3 entries (emitted rgb, transmittance),
// front scalar fastest, then back scalar, then length. Included by
// pt_common.glsl after the table's declaration (psiTable).

vec4 preintEntry(int front, int back, int length, int n) {
  int i = 4 + 4 * ((length * n + back) * n + front);
  return vec4(psiTable[i], psiTable[i + 1], psiTable[i + 2], psiTable[i + 3]);
}

// vec4(emitted, transmittance) of the segment of length L whose scalar runs
// from sf (front) to sb (back): trilinear between the eight nearest entries,
// coordinates clamped to the table.
vec4 preintLookup(float sf, float sb, float L) {
  float sMin = psiTable[0], sMax = psiTable[1], lMax = psiTable[2];
  int n = int(psiTable[3]);
  float n1 = float(n - 1);
  vec3 g = clamp(vec3((sf - sMin) / (sMax - sMin), (sb - sMin) / (sMax - sMin), L / lMax), 0.0, 1.0) * n1;
  vec3 i0 = min(floor(g), vec3(n1 - 1.0));
  vec3 f = g - i0;
  int x = int(i0.x), y = int(i0.y), z = int(i0.z);
  vec4 c00 = mix(preintEntry(x, y, z, n), preintEntry(x + 1, y, z, n), f.x);
  vec4 c10 = mix(preintEntry(x, y + 1, z, n), preintEntry(x + 1, y + 1, z, n), f.x);
  vec4 c01 = mix(preintEntry(x, y, z + 1, n), preintEntry(x + 1, y, z + 1, n), f.x);
  vec4 c11 = mix(preintEntry(x, y + 1, z + 1, n), preintEntry(x + 1, y + 1, z + 1, n), f.x);
  return mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
}
