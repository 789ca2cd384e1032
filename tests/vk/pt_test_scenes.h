// Analytic scenes for the projected-tetrahedra tests: a cube [-1, 1]^3 cut
// into n^3 Kuhn cells (6 tets each, conforming), a scalar field given as a
// function of position, and specs built in code so that every parameter is
// visible in the test.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "mesh/tet_mesh.h"
#include "spec/spec.h"
#include "vk/pt/pt_renderer.h"

namespace vkvr::test {

inline Volume cubeVolume(int n, const std::function<double(const glm::dvec3&)>& field, double half = 1.0) {
  Volume v;
  auto id = [n](int i, int j, int k) { return int32_t((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        v.mesh.points.push_back(half * (glm::dvec3(i, j, k) * (2.0 / n) - 1.0));
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms) {
          std::array<int, 3> c = {i, j, k};
          std::array<int32_t, 4> tet;
          tet[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            tet[s + 1] = id(c[0], c[1], c[2]);
          }
          const auto& P = v.mesh.points;
          if (signedVolume(P[tet[0]], P[tet[1]], P[tet[2]], P[tet[3]]) < 0) std::swap(tet[2], tet[3]);
          v.mesh.tets.push_back(tet);
        }
  for (const auto& p : v.mesh.points) v.scalar.push_back(field(p));
  v.location = FieldLocation::Vertex;
  v.topology = buildTopology(v.mesh);
  return v;
}

// The same tets in a shuffled order (and topology rebuilt), for sort tests.
inline Volume shuffled(Volume v, unsigned seed) {
  std::mt19937 rng(seed);
  std::shuffle(v.mesh.tets.begin(), v.mesh.tets.end(), rng);
  v.topology = buildTopology(v.mesh);
  return v;
}

// A spec looking at the cube from +z (orthographic window [-1.5, 1.5]^2, or a
// perspective eye at distance `distance`).
inline Spec cubeSpec(Projection projection, int size, double distance = 5.0) {
  Spec s;
  s.view.projection = projection;
  s.view.eye = {0.3, 0.2, distance};
  s.view.look_at = {0, 0, 0};
  s.view.up = {0, 1, 0};
  if (projection == Projection::Perspective) {
    s.view.view_plane_distance = 1.0;
    const double h = 1.6 / (distance - 1.0);
    s.view.left = s.view.bottom = -h;
    s.view.right = s.view.top = h;
  } else {
    s.view.left = s.view.bottom = -1.5;
    s.view.right = s.view.top = 1.5;
  }
  s.view.near = 0.01;
  s.view.far = 100;
  s.image.width = s.image.height = size;
  s.background.color = {0.1, 0.2, 0.3};
  s.renderer.method = "pt";
  return s;
}

inline TransferPoint point(double s, glm::dvec3 c, double tau) {
  TransferPoint p;
  p.s = s;
  p.color = c;
  p.extinction = tau;
  return p;
}

// A non-linear field and a transfer function with breakpoints (one of them a
// discontinuity), so that the fragment stage must split segments as the CPU
// does (and, lit, every tet has its own gradient).
// The shading tests' lighting: the given model and lights, a coloured
// ambient light and a material with every term.
inline LightingSpec lighting(const std::string& model, std::vector<LightingSpec::Light> lights, bool twoSided = true) {
  LightingSpec l;
  l.model = model;
  l.ambient = {0.2, 0.3, 0.4};
  l.material = {0.5, 0.7, model == "lambert" ? 0.0 : 0.4, 10};
  l.lights = std::move(lights);
  l.two_sided = twoSided;
  return l;
}

inline double bendingField(const glm::dvec3& p) { return 0.5 + 0.4 * std::sin(1.3 * p.x + 0.7 * p.y) * std::cos(0.9 * p.z); }
inline void bendingTransfer(Spec& spec) {
  spec.transfer_function.points = {point(0.2, {0.1, 0.2, 0.9}, 0.2), point(0.45, {0.9, 0.3, 0.1}, 2.5),
                                   point(0.55, {0.2, 0.9, 0.3}, 0.4), point(0.55, {1.0, 1.0, 0.2}, 1.2),
                                   point(0.8, {0.5, 0.1, 0.6}, 3.0)};
}

// Lavapipe or a GPU, once per test program; tests skip visibly without one.
inline pt::PtRenderer* renderer() {
  static std::unique_ptr<pt::PtRenderer> r = []() -> std::unique_ptr<pt::PtRenderer> {
    try {
      return std::make_unique<pt::PtRenderer>();
    } catch (const std::exception&) {
      return nullptr;
    }
  }();
  return r.get();
}
#define VKVR_REQUIRE_VULKAN()                                                    \
  if (!::vkvr::test::renderer()) GTEST_SKIP() << "no Vulkan device (install mesa-vulkan-drivers)"

struct Difference {
  double maxAbs = 0, meanAbs = 0;
  int64_t pixels = 0;
};
// Per-channel differences over pixels that are not background in either image
// (alpha > 0 in a or b).
inline Difference difference(const ImageRGBA& a, const ImageRGBA& b) {
  Difference d;
  double sum = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const float *p = a.at(x, y), *q = b.at(x, y);
      if (!(p[3] > 0) && !(q[3] > 0)) continue;
      ++d.pixels;
      for (int c = 0; c < 4; ++c) {
        const double e = std::fabs(double(p[c]) - double(q[c]));
        d.maxAbs = std::max(d.maxAbs, e);
        sum += e;
      }
    }
  d.meanAbs = d.pixels ? sum / (4.0 * d.pixels) : 0;
  return d;
}

}  // namespace vkvr::test
