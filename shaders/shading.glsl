// The GLSL twin of renderer/optics/shading.h (the illumination model of the
// generation spec; specs/README.md, "lighting", has the formulas), in float.
// tests/vk/optics_glsl_test.cpp proves it agrees with the C++ lightFactors
// and shadedColor on random normals, lights and views.
//
// The includer defines VKVR_LIGHTING_BINDING, the binding of the lighting
// table: a uniform texel buffer of vec4 (vk/pt/pt_renderer.cpp's
// lightingTexels writes it), so that the table's length needs no constant:
//   0: k_a * ambient (rgb), model (0 lambert, 1 phong, 2 blinn_phong)
//   1: k_d, k_s, specular power, two-sided (1 or 0)
//   2: number of lights
//   3 + 2i: light i's vector (directional and headlight: the unit vector
//           toward the light; point: its position in the includer's frame),
//           1 for a point light, else 0
//   4 + 2i: light i's colour
layout(set = 0, binding = VKVR_LIGHTING_BINDING) uniform samplerBuffer lightingTexels;

const int kLambert = 0;
const int kPhong = 1;
const int kBlinnPhong = 2;

// D (diffuse and ambient, per channel) and S (specular) at position with unit
// normal n (the gradient's, before the two-sided turn), seen along toEye
// (unit, toward the eye). As shading.cpp's lightFactors, branch for branch.
void lightFactors(vec3 normal, vec3 position, vec3 toEye, out vec3 D, out vec3 S) {
  vec4 h0 = texelFetch(lightingTexels, 0), h1 = texelFetch(lightingTexels, 1);
  int model = int(h0.w);
  float kd = h1.x, ks = h1.y, power = h1.z;
  vec3 n = h1.w != 0.0 && dot(normal, toEye) < 0.0 ? -normal : normal;
  D = h0.rgb;
  S = vec3(0.0);
  int lights = int(texelFetch(lightingTexels, 2).x);
  for (int i = 0; i < lights; ++i) {
    vec4 v = texelFetch(lightingTexels, 3 + 2 * i);
    vec3 color = texelFetch(lightingTexels, 4 + 2 * i).rgb;
    vec3 l = v.xyz;
    if (v.w != 0.0) {
      vec3 d = v.xyz - position;
      float len = length(d);
      if (!(len > 0.0)) continue;  // the light is at the point: no direction to it
      l = d / len;
    }
    float nl = dot(n, l);
    if (!(nl > 0.0)) continue;
    D += kd * nl * color;
    float sigma = 0.0;
    if (model == kPhong) {
      sigma = max(0.0, dot(2.0 * nl * n - l, toEye));
    } else if (model == kBlinnPhong) {
      vec3 hv = l + toEye;
      float hl = length(hv);
      if (hl > 0.0) sigma = max(0.0, dot(n, hv) / hl);
    }
    if (sigma > 0.0) S += ks * pow(sigma, power) * color;
  }
}

// The colour-table value that, put in the unshaded optical model, gives the
// shaded glow where D and S are constant along the piece: williams_max
// kappa D + S, wilhelms_van_gelder c D + tau S (optics.glsl's glow codes).
vec3 shadedColor(vec3 color, float tau, vec3 D, vec3 S, int glow) {
  return glow == kGlowWilliamsMax ? color * D + S : color * D + tau * S;
}
