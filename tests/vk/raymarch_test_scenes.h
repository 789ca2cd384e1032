// Analytic lattice scenes for the ray-marcher tests: a regular or
// rectilinear lattice over [-1, 1]^3 (before its placement) with a scalar
// given as a function of world position, its trilinear interpolant in double
// (the reference's), and a brute-force reference march of the defining
// integral, independent of the renderers' piecewise integration.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include <gtest/gtest.h>

#include "camera/camera.h"
#include "mesh/tet_mesh.h"
#include "pt_test_scenes.h"
#include "spec/spec.h"
#include "transfer/transfer_function.h"
#include "vk/raymarch/raymarch_renderer.h"

namespace vkvr::test {

// n samples per axis over [-1, 1] (rectilinear: squeezed towards -1 by
// x -> 2 ((x + 1) / 2)^1.5 - 1), placed by worldFromLattice; the scalar is
// field(world position) at each sample.
inline Volume latticeVolume(std::array<int, 3> n, const std::function<double(const glm::dvec3&)>& field,
                            bool rectilinear = false, const glm::dmat4& worldFromLattice = glm::dmat4(1.0)) {
  Volume v;
  RegularGrid g;
  g.dims = n;
  g.rectilinear = rectilinear;
  g.sampleType = "float64";
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < n[size_t(a)]; ++i) {
      const double u = double(i) / (n[size_t(a)] - 1);
      g.coords[size_t(a)].push_back(rectilinear ? 2.0 * std::pow(u, 1.5) - 1.0 : 2.0 * u - 1.0);
    }
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        v.scalar.push_back(field(glm::dvec3(worldFromLattice * glm::dvec4(g.latticePoint(i, j, k), 1.0))));
  v.lattice = g;
  v.worldFromLattice = worldFromLattice;
  v.location = FieldLocation::Vertex;
  return v;
}

// A placement that is not the identity: scaled per axis, rotated, moved.
inline glm::dmat4 tilted() {
  glm::dmat4 m(1.0);
  const double a = 0.4, b = 0.25;
  const glm::dmat3 rz(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
  const glm::dmat3 rx(1, 0, 0, 0, std::cos(b), std::sin(b), 0, -std::sin(b), std::cos(b));
  const glm::dmat3 l = rx * rz * glm::dmat3(0.9, 0, 0, 0, 0.7, 0, 0, 0, 0.8);
  for (int c = 0; c < 3; ++c) m[c] = glm::dvec4(l[c], 0.0);
  m[3] = glm::dvec4(0.1, -0.05, 0.08, 1.0);
  return m;
}

// A genuinely trilinear field (xy, yz, xz and xyz terms) and a transfer
// function with kinks and a discontinuity, so that the cubic crosses table
// points inside cells, against the brute-force march.
inline double bentField(const glm::dvec3& p) {
  return 0.5 + 0.3 * std::sin(1.7 * p.x + 0.4) * std::cos(1.3 * p.y) + 0.25 * p.x * p.y * p.z + 0.1 * p.z;
}
inline void bentTransfer(Spec& s) {
  s.transfer_function.points = {point(0.2, {0.1, 0.2, 0.9}, 0.2), point(0.45, {0.9, 0.3, 0.1}, 2.5),
                                point(0.55, {0.2, 0.9, 0.3}, 0.4), point(0.55, {1.0, 1.0, 0.2}, 1.2),
                                point(0.8, {0.5, 0.1, 0.6}, 3.0)};
}

// The trilinear interpolant of the volume's samples at world points (which
// must lie in the lattice's box).
class TrilinearSampler {
 public:
  explicit TrilinearSampler(const Volume& v) : v_(v), latticeFromWorld_(glm::inverse(v.worldFromLattice)) {}
  double operator()(const glm::dvec3& p) const {
    const RegularGrid& g = *v_.lattice;
    const glm::dvec3 l = glm::dvec3(latticeFromWorld_ * glm::dvec4(p, 1.0));
    int i[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      const auto& c = g.coords[size_t(a)];
      const double x = std::clamp(l[a], c.front(), c.back());
      i[a] = int(std::clamp<long>(std::upper_bound(c.begin(), c.end(), x) - c.begin() - 1, 0, long(c.size()) - 2));
      f[a] = (x - c[size_t(i[a])]) / (c[size_t(i[a]) + 1] - c[size_t(i[a])]);
    }
    double s = 0;
    for (int corner = 0; corner < 8; ++corner) {
      double w = 1;
      size_t index = 0, stride = 1;
      for (int a = 0; a < 3; ++a) {
        const int bit = (corner >> a) & 1;
        w *= bit ? f[a] : 1.0 - f[a];
        index += size_t(i[a] + bit) * stride;
        stride *= size_t(g.dims[size_t(a)]);
      }
      s += w * v_.scalar[index];
    }
    return s;
  }

 private:
  const Volume& v_;
  glm::dmat4 latticeFromWorld_;
};

// The ray's parameter interval inside the volume's (placed) box, clipped to
// [tMin, tMax]; empty when t1 <= t0.
inline std::pair<double, double> boxInterval(const Volume& v, const Ray& r) {
  const glm::dmat4 inv = glm::inverse(v.worldFromLattice);
  const glm::dvec3 o = glm::dvec3(inv * glm::dvec4(r.origin, 1.0)), d = glm::dvec3(inv * glm::dvec4(r.direction, 0.0));
  double t0 = r.tMin, t1 = r.tMax;
  for (int a = 0; a < 3; ++a) {
    const auto& c = v.lattice->coords[size_t(a)];
    if (d[a] == 0) {
      if (o[a] < c.front() || o[a] > c.back()) return {0, -1};
      continue;
    }
    double ta = (c.front() - o[a]) / d[a], tb = (c.back() - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return {t0, t1};
}

// The emission-absorption integral along the ray by brute force: `steps`
// midpoint pieces over the box interval, each homogeneous at the interpolant
// and the table evaluated pointwise, composited back to front over the
// background. Returns (rgb, alpha) as the renderers write a pixel.
inline glm::dvec4 referencePixel(const Volume& v, const Spec& spec, const Ray& ray, const glm::dvec3& background,
                                 int steps) {
  const TransferFunction tf(spec.transfer_function);
  const TrilinearSampler field(v);
  const auto [t0, t1] = boxInterval(v, ray);
  glm::dvec3 light(0.0);
  double T = 1.0;
  if (t1 > t0) {
    const double h = (t1 - t0) / steps;
    for (int k = 0; k < steps; ++k) {  // front to back
      const TransferSample s = tf.evaluate(field(ray.origin + (t0 + (k + 0.5) * h) * ray.direction));
      const double tau = spec.optical_model.model == OpticalModel::EmissionOnly ? 0.0 : s.extinction;
      const double stepT = std::exp(-tau * h);
      const glm::dvec3 glow = spec.optical_model.glow == Glow::WilliamsMax ? s.color * s.extinction : s.color;
      // int_0^h g e^{-tau x} dx
      const double weight = tau * h > 1e-8 ? (1.0 - stepT) / tau : h;
      if (spec.optical_model.model != OpticalModel::AbsorptionOnly) light += T * glow * weight;
      T *= stepT;
    }
  }
  return glm::dvec4(light + T * background, 1.0 - T);
}

// Lavapipe or a GPU, once per test program; tests skip visibly without one.
inline raymarch::RaymarchRenderer* raymarcher() {
  static std::unique_ptr<raymarch::RaymarchRenderer> r = []() -> std::unique_ptr<raymarch::RaymarchRenderer> {
    try {
      return std::make_unique<raymarch::RaymarchRenderer>();
    } catch (const std::exception&) {
      return nullptr;
    }
  }();
  return r.get();
}
#define VKVR_REQUIRE_RAYMARCHER()                                                 \
  if (!::vkvr::test::raymarcher()) GTEST_SKIP() << "no Vulkan device (install mesa-vulkan-drivers)"

}  // namespace vkvr::test
