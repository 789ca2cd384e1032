// The ray marcher's lighting (raymarch.comp compiled with VKVR_SHADED into
// raymarch_shaded.comp; docs/raymarch.md, "Shading"): the normal's gradient
// (kGradient) and where the lighting model (shading.glsl, the spec's
// formulas) is evaluated (kPerVoxel). The shaded glow is g D + tau S
// (specs/README.md, "lighting"); D = 1, S = 0 where |grad s| <= the floor.
//   analytic  the trilinear interpolant's own gradient at the sample (exact);
//   central   central differences of the interpolant one cell either side of
//             the sample along each axis, as vtkGPUVolumeRayCastMapper
//             samples its texture (clamped to the lattice, divided by the
//             distance the two points lie apart: exact for a linear field up
//             to the faces);
//   sobel     the 3x3x3 Sobel operator at the voxels (the derivative axis
//             one-sided at the faces, the other two smoothed 1 2 1 with
//             their edges repeated), trilinearly interpolated;
//   per_voxel the factors D and S at the cell's eight voxels from their
//             central or Sobel gradients, trilinearly interpolated.
// The includer defines frame, kGradient, kPerVoxel, kGlow, sampleAt,
// boundary, fieldAt, cellGradient, worldGradient, worldFromEye and gToEye;
// gradients are in the march's space S and go to the world by frame.gradX..Z (transpose of dS/dworld), positions by posX..Z.

const int kAnalytic = 0, kCentral = 1, kSobel = 2;

// The cell the lighting was last asked about, with what it needs.
struct ShadeCell {
  ivec3 cell;
  vec3 lo, size;  // the cell's box in S
  float v[8];     // the corner scalars, corner i + 2 j + 4 k
  vec3 G[8];      // sobel, or per_voxel: the corners' gradients in S
  vec3 D[8], S[8];  // per_voxel: the corners' factors
};
ShadeCell gShade;

// D and S at S-point p whose gradient in S is gS (gradientNormal, lightFactors).
void factorsAt(vec3 gS, vec3 p, out vec3 D, out vec3 S) {
  vec3 g = worldGradient(gS);
  float len = length(g);
  if (!(len > frame.shade.x) || !(len > 0.0)) {
    D = vec3(1.0);
    S = vec3(0.0);
    return;
  }
  lightFactors(-g / len, worldFromEye(p), gToEye, D, S);
}

// The gradient in S at index point q from its voxel neighbours.
vec3 voxelGradient(ivec3 q) {
  vec3 g;
  for (int a = 0; a < 3; ++a) {
    ivec3 e = ivec3(0);
    e[a] = 1;
    ivec3 qa = q[a] > 0 ? q - e : q, qb = q[a] < frame.dims[a] - 1 ? q + e : q;
    float diff = 0.0;
    if (kGradient == kSobel) {
      int b = (a + 1) % 3, c = (a + 2) % 3;
      for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j) {
          ivec3 o = ivec3(0);
          o[b] = i;
          o[c] = j;
          ivec3 hi = frame.dims.xyz - 1;
          diff += float((2 - abs(i)) * (2 - abs(j))) * (sampleAt(clamp(qb + o, ivec3(0), hi)) - sampleAt(clamp(qa + o, ivec3(0), hi)));
        }
      diff /= 16.0;
    } else {
      diff = sampleAt(qb) - sampleAt(qa);
    }
    g[a] = diff / (boundary(a, qb[a]) - boundary(a, qa[a]));
  }
  return g;
}

void loadShadeCell(ivec3 cell) {
  gShade.cell = cell;
  gShade.lo = vec3(boundary(0, cell.x), boundary(1, cell.y), boundary(2, cell.z));
  gShade.size = vec3(boundary(0, cell.x + 1), boundary(1, cell.y + 1), boundary(2, cell.z + 1)) - gShade.lo;
  for (int k = 0; k < 8; ++k) {
    ivec3 q = cell + ivec3(k & 1, (k >> 1) & 1, k >> 2);
    gShade.v[k] = sampleAt(q);
    if (kGradient == kSobel || kPerVoxel) gShade.G[k] = voxelGradient(q);
    if (kPerVoxel) factorsAt(gShade.G[k], vec3(boundary(0, q.x), boundary(1, q.y), boundary(2, q.z)), gShade.D[k], gShade.S[k]);
  }
}

vec3 trilinear(vec3 c[8], vec3 u) {
  vec3 x0 = mix(c[0], c[1], u.x), x1 = mix(c[2], c[3], u.x), x2 = mix(c[4], c[5], u.x), x3 = mix(c[6], c[7], u.x);
  return mix(mix(x0, x1, u.y), mix(x2, x3, u.y), u.z);
}

// The trilinear interpolant's gradient in S at cell coordinates u.
vec3 analyticGradient(vec3 u) { return cellGradient(gShade.v, gShade.size, u); }

vec3 centralGradient(vec3 p) {
  vec3 g;
  for (int a = 0; a < 3; ++a) {
    vec3 e = vec3(0.0);
    e[a] = gShade.size[a];
    vec3 pa = clamp(p - e, frame.boxLo.xyz, frame.boxHi.xyz), pb = clamp(p + e, frame.boxLo.xyz, frame.boxHi.xyz);
    g[a] = (fieldAt(pb) - fieldAt(pa)) / (pb[a] - pa[a]);
  }
  return g;
}

// D and S at cell coordinates u of gShade's cell.
void shadeFactors(vec3 u, out vec3 D, out vec3 S) {
  if (kPerVoxel) {
    D = trilinear(gShade.D, u);
    S = trilinear(gShade.S, u);
    return;
  }
  vec3 p = gShade.lo + u * gShade.size;
  vec3 g = kGradient == kAnalytic ? analyticGradient(u) : kGradient == kCentral ? centralGradient(p) : trilinear(gShade.G, u);
  factorsAt(g, p, D, S);
}

// Fixed steps: D and S at S-point p.
void factorsAtPoint(vec3 p, out vec3 D, out vec3 S) {
  vec3 f = indexOf(p);
  ivec3 i = min(ivec3(floor(f)), frame.dims.xyz - 2);
  if (i != gShade.cell) loadShadeCell(i);
  shadeFactors(f - vec3(i), D, S);
}
// The table's (rgb, tau) at p with its colour the one that puts the shaded
// glow into the unshaded model (shadedColor).
vec4 shadedEntry(vec3 p, vec4 entry) {
  vec3 D, S;
  factorsAtPoint(p, D, S);
  return vec4(shadedColor(entry.rgb, max(entry.w, 0.0), D, S, kGlow), entry.w);
}

// --- step=cells: the segment from gSegU0 to gSegU1 (cell coordinates) ------

vec3 gSegU0, gSegU1;
// Where along the segment (x in (0, 1), ascending) the analytic per-sample
// factors are not smooth, as the exact integrator cuts (optics/shading.h's
// shadingBreaks): n.V = 0 (the two-sided turn), |grad s| = the floor (the
// unshaded jump), and per light n.L = 0 (the diffuse kink, the specular
// jump) and the specular kink (phong R.V = 0, blinn_phong n.H = 0), point
// lights too. Each is a low-degree polynomial along the segment (grad s is
// a quadratic in x) and is found here from its values: its sign scanned at
// kScan + 1 points, each change bisected to float precision. (A pair of
// roots inside one scan interval is missed: the quadrature then sees a
// kink of the factor, not a jump.) trilinear_cell.glsl ends its pieces
// there (cellPieceCut).
const int kMaxCuts = 24;
float gCuts[kMaxCuts];
int gCutCount;
const int kShadedParts = 8;  // Gauss parts per shaded cell segment at least (trilinear_cell.glsl)
const int kScan = 8;
const int kMaxKinks = 2 + 2 * 8;  // the kinks of at most 8 lights are cut

// Kink i's value at x: 0 two-sided n.V, 1 |grad s| - floor, 2 + 2l light l's
// n.L, 3 + 2l its specular kink.
float kinkAt(int i, float x) {
  vec3 u = mix(gSegU0, gSegU1, x);
  vec3 g = worldGradient(analyticGradient(u));
  float len = length(g);
  if (i == 1) return len - frame.shade.x;
  if (!(len > 0.0)) return 0.0;
  vec3 n = -g / len;
  if (i == 0) return dot(n, gToEye);
  if (texelFetch(lightingTexels, 1).w != 0.0 && dot(n, gToEye) < 0.0) n = -n;  // two-sided
  vec4 v = texelFetch(lightingTexels, 3 + 2 * ((i - 2) / 2));
  vec3 l = v.xyz;
  if (v.w != 0.0) l = normalize(v.xyz - worldFromEye(gShade.lo + u * gShade.size));
  float nl = dot(n, l);
  if (i % 2 == 0) return nl;
  int model = int(texelFetch(lightingTexels, 0).w);
  if (model == kPhong) return dot(2.0 * nl * n - l, gToEye);
  vec3 h = l + gToEye;
  return length(h) > 0.0 ? dot(n, h) : 0.0;
}

void addCut(float x) {
  if (gCutCount == kMaxCuts) return;
  int j = gCutCount++;
  for (; j > 0 && gCuts[j - 1] > x; --j) gCuts[j] = gCuts[j - 1];
  gCuts[j] = x;
}

void segmentCuts() {
  gCutCount = 0;
  if (kGradient != kAnalytic || kPerVoxel) return;
  // The kinks the lighting has: the turn only two-sided, the floor only
  // above 0, a specular kink only under phong and blinn_phong.
  bool twoSided = texelFetch(lightingTexels, 1).w != 0.0, specular = int(texelFetch(lightingTexels, 0).w) != kLambert;
  int lights = min(int(texelFetch(lightingTexels, 2).x), 8);
  int used[kMaxKinks];
  int kinks = 0;
  if (twoSided) used[kinks++] = 0;
  if (frame.shade.x > 0.0) used[kinks++] = 1;
  for (int l = 0; l < lights; ++l) {
    used[kinks++] = 2 + 2 * l;
    if (specular) used[kinks++] = 3 + 2 * l;
  }
  for (int j = 0; j < kinks; ++j) {
    int i = used[j];
    float xa = 0.0, fa = kinkAt(i, 0.0);
    for (int k = 1; k <= kScan; ++k) {
      float xb = float(k) / float(kScan), fb = kinkAt(i, xb);
      if ((fa < 0.0) != (fb < 0.0) && fa != 0.0 && fb != 0.0) {
        // Regula falsi, Illinois: superlinear on these smooth functions.
        float lo = xa, hi = xb, flo = fa, fhi = fb, x = xa;
        int side = 0;
        for (int it = 0; it < 16 && hi - lo > 2e-7; ++it) {
          x = (lo * fhi - hi * flo) / (fhi - flo);
          if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
          float fx = kinkAt(i, x);
          if (fx == 0.0) break;
          if ((fx < 0.0) == (flo < 0.0)) {
            lo = x;
            flo = fx;
            if (side == -1) fhi *= 0.5;
            side = -1;
          } else {
            hi = x;
            fhi = fx;
            if (side == 1) flo *= 0.5;
            side = 1;
          }
        }
        addCut(x);
      }
      xa = xb;
      fa = fb;
    }
  }
}

// The shaded glow at x of the segment (trilinear_cell.glsl's Gauss nodes).
vec3 shadedGlow(vec3 g, float tau, float x) {
  vec3 D, S;
  shadeFactors(mix(gSegU0, gSegU1, x), D, S);
  return g * D + max(tau, 0.0) * S;
}
