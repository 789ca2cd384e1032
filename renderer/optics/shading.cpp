// The illumination model (shading.h has the formulas).
#include "optics/shading.h"

#include <algorithm>
#include <cmath>

namespace vkvr {

bool Illumination::hasPointLights() const {
  for (const ShadingLight& l : lights)
    if (l.point) return true;
  return false;
}

glm::dvec3 Illumination::maxDiffuse() const {
  glm::dvec3 d = ka * ambient;
  for (const ShadingLight& l : lights) d += kd * l.color;
  return d;
}

glm::dvec3 Illumination::maxSpecular() const {
  glm::dvec3 s(0.0);
  if (model == IlluminationModel::Lambert) return s;
  for (const ShadingLight& l : lights) s += ks * l.color;
  return s;
}

bool gridShaded(const Spec& spec, int grid) {
  return spec.lighting.model != "none" && spec.optical_model.model != OpticalModel::AbsorptionOnly && grid >= 0 &&
         spec.dataset.grids[size_t(grid)].shaded;
}

Illumination illuminationOf(const LightingSpec& lighting, const glm::dvec3& towardEye) {
  Illumination il;
  il.model = lighting.model == "phong"         ? IlluminationModel::Phong
             : lighting.model == "blinn_phong" ? IlluminationModel::BlinnPhong
                                               : IlluminationModel::Lambert;
  il.ambient = lighting.ambient;
  il.ka = lighting.material.ambient;
  il.kd = lighting.material.diffuse;
  il.ks = il.model == IlluminationModel::Lambert ? 0.0 : lighting.material.specular;
  il.power = lighting.material.specular_power;
  il.twoSided = lighting.two_sided;
  il.gradientFloor = lighting.gradient_floor;
  for (const LightingSpec::Light& l : lighting.lights) {
    ShadingLight s;
    s.color = l.color;
    if (l.type == "point") {
      s.point = true;
      s.vector = l.position_or_direction;
    } else if (l.type == "directional") {
      s.vector = -glm::normalize(l.position_or_direction);  // the light travels along direction
    } else {  // headlight: from the eye, along the view direction
      s.vector = glm::normalize(towardEye);
    }
    il.lights.push_back(s);
  }
  return il;
}

LightFactors lightFactors(const Illumination& il, const glm::dvec3& normal, const glm::dvec3& position,
                          const glm::dvec3& toEye) {
  const glm::dvec3 n = il.twoSided && glm::dot(normal, toEye) < 0 ? -normal : normal;
  LightFactors f;
  f.diffuse = il.ka * il.ambient;
  for (const ShadingLight& light : il.lights) {
    glm::dvec3 l = light.vector;
    if (light.point) {
      const glm::dvec3 d = light.vector - position;
      const double len = glm::length(d);
      if (!(len > 0)) continue;  // the light is at the point: no direction to it
      l = d / len;
    }
    const double nl = glm::dot(n, l);
    if (!(nl > 0)) continue;
    f.diffuse += il.kd * nl * light.color;
    double sigma = 0;
    if (il.model == IlluminationModel::Phong) {
      sigma = std::max(0.0, glm::dot(2 * nl * n - l, toEye));
    } else if (il.model == IlluminationModel::BlinnPhong) {
      const glm::dvec3 h = l + toEye;
      const double hl = glm::length(h);
      if (hl > 0) sigma = std::max(0.0, glm::dot(n, h) / hl);
    }
    if (sigma > 0) f.specular += il.ks * std::pow(sigma, il.power) * light.color;
  }
  return f;
}

void shadingBreaks(const Illumination& il, const bernstein::Poly<glm::dvec3, 3>& g, const glm::dvec3& p0,
                   const glm::dvec3& p1, const glm::dvec3& toEye, std::vector<double>& out) {
  using bernstein::Poly;
  const size_t start = out.size();
  auto along = [&g](const glm::dvec3& v) { return Poly<double, 3>{glm::dot(g[0], v), glm::dot(g[1], v), glm::dot(g[2], v)}; };
  const Poly<double, 3> gv = along(toEye);
  if (il.twoSided) bernstein::levelRoots(gv, 0.0, out);
  const Poly<double, 5> g2 = bernstein::dot(g, g);
  if (il.gradientFloor > 0) bernstein::levelRoots(g2, il.gradientFloor * il.gradientFloor, out);
  for (const ShadingLight& light : il.lights) {
    if (light.point) {
      const Poly<glm::dvec3, 2> toLight{light.vector - p0, light.vector - p1};
      bernstein::levelRoots(bernstein::dot(g, toLight), 0.0, out);
      continue;
    }
    const Poly<double, 3> gl = along(light.vector);
    bernstein::levelRoots(gl, 0.0, out);
    if (il.model == IlluminationModel::Phong) {
      Poly<double, 5> rv = bernstein::multiply(gl, gv);
      const double lv = glm::dot(light.vector, toEye);
      for (size_t k = 0; k < 5; ++k) rv[k] = 2 * rv[k] - lv * g2[k];
      bernstein::levelRoots(rv, 0.0, out);
    } else if (il.model == IlluminationModel::BlinnPhong) {
      const glm::dvec3 h = light.vector + toEye;
      if (glm::length(h) > 0) bernstein::levelRoots(along(h), 0.0, out);
    }
  }
  std::sort(out.begin() + std::ptrdiff_t(start), out.end());
  out.erase(std::unique(out.begin() + std::ptrdiff_t(start), out.end()), out.end());
}

std::optional<glm::dvec3> gradientNormal(const glm::dvec3& g, double floor) {
  const double len = glm::length(g);
  if (!(len > floor) || !(len > 0)) return std::nullopt;
  return -g / len;
}

glm::dvec3 shadedColor(const glm::dvec3& color, double tau, const LightFactors& f, Glow glow) {
  return glow == Glow::WilliamsMax ? color * f.diffuse + f.specular : color * f.diffuse + tau * f.specular;
}

glm::dvec3 surfaceColor(const glm::dvec3& color, const LightFactors& f) { return color * f.diffuse + f.specular; }

}  // namespace vkvr
