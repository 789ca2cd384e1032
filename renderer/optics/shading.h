// The illumination model of the generation spec (specs/README.md,
// "lighting", writes out every formula): how lights shade the volume's
// emission and the surfaces' colours. This is the one C++ statement of it
// (the GPU renderers do not shade yet: they refuse lit specs).
//
// At a point x with unit normal n, seen from the eye along the unit vector V
// (from x toward the eye), with lights l of colour C_l whose unit vector
// toward the light is L_l (directional: minus the direction the light
// travels; headlight: toward the eye along the view direction, w; point:
// normalize(P_l - x)):
//     two-sided: n is turned to face the viewer (n := -n where n.V < 0)
//     D = k_a A + k_d sum_l C_l max(0, n.L_l)                  (per channel)
//     S = k_s sum_l C_l [n.L_l > 0] sigma_l
//         phong:       sigma = max(0, R.V)^p, R = 2 (n.L) n - L
//         blinn_phong: sigma = max(0, n.H)^p, H = normalize(L + V) (0 where L + V = 0)
//         lambert:     S = 0
// The volume's glow g (kappa tau under williams_max, c under
// wilhelms_van_gelder) becomes g_shaded = g D + tau S: ambient and diffuse
// light take the sample's colour, the specular highlight does not (it is the
// light's colour) and is scaled by the extinction (the density of what
// reflects), as a ray caster compositing a sample's shaded colour with its
// opacity does. Where |grad s| <= gradient_floor the glow is g, unshaded.
// A surface of colour c is seen as c D + S.
#pragma once

#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "optics/bernstein.h"
#include "spec/spec.h"

namespace vkvr {

enum class IlluminationModel { Lambert, Phong, BlinnPhong };

struct ShadingLight {
  bool point = false;
  glm::dvec3 vector{0.0};  // directional: the unit vector toward the light; point: its position
  glm::dvec3 color{1.0};
};

struct Illumination {
  IlluminationModel model = IlluminationModel::Lambert;
  glm::dvec3 ambient{0.0};
  std::vector<ShadingLight> lights;
  double ka = 1, kd = 1, ks = 0, power = 1;
  bool twoSided = true;
  double gradientFloor = 0.0;

  bool hasPointLights() const;
  // Upper bounds of D and S over every normal and position (per channel).
  glm::dvec3 maxDiffuse() const;
  glm::dvec3 maxSpecular() const;
};

// The spec's lighting (model other than "none"); towardEye is the camera's
// w (unit, from the scene toward the eye), which a headlight shines along.
Illumination illuminationOf(const LightingSpec& lighting, const glm::dvec3& towardEye);

// Whether lighting shades the volume of dataset grid `grid` (-1: none): a lit
// spec, a grid not marked unshaded, an optical model with a glow to shade.
bool gridShaded(const Spec& spec, int grid);

// D and S at position with unit normal n (as the gradient gives it, before
// the two-sided turn), seen along toEye (unit, toward the eye).
struct LightFactors {
  glm::dvec3 diffuse{0.0};   // D
  glm::dvec3 specular{0.0};  // S
};
LightFactors lightFactors(const Illumination& illumination, const glm::dvec3& n, const glm::dvec3& position,
                          const glm::dvec3& toEye);

// The normal -g/|g| of a gradient g, or nothing where |g| <= floor (and
// where g = 0): there the sample is unshaded.
std::optional<glm::dvec3> gradientNormal(const glm::dvec3& gradient, double floor);

// The colour-table value that, put in the unshaded optical model, gives
// g_shaded where the factors are constant: williams_max kappa D + S (since
// g = kappa tau), wilhelms_van_gelder c D + tau S.
glm::dvec3 shadedColor(const glm::dvec3& color, double tau, const LightFactors& f, Glow glow);

// Where along a piece x in (0, 1) the factors D and S are not smooth, for a
// gradient that is a quadratic in x (Bernstein; a tet's is constant) and
// positions p0 + x (p1 - p0), seen along toEye: the roots of g.L (the
// diffuse term's kink and the specular term's jump) for every light, of
// g.V (the two-sided turn), of |g| = gradient_floor, and for directional
// lights of the specular term's own kink (phong: R.V = 0, i.e.
// 2 (g.L)(g.V) - (L.V)|g|^2 = 0; blinn_phong: g.H = 0). All are polynomials
// in x; a point light's R.V and n.H are not, and are left to the adaptive
// quadrature (the kink of max(0, y)^p is mild for p >= 1). Appended,
// ascending, distinct.
void shadingBreaks(const Illumination& illumination, const bernstein::Poly<glm::dvec3, 3>& gradient,
                   const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& toEye, std::vector<double>& out);

// A surface of colour c: c D + S.
glm::dvec3 surfaceColor(const glm::dvec3& color, const LightFactors& f);

}  // namespace vkvr
