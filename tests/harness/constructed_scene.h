// Constructed benchmarks for the alignment tests: a box of unit cubes split
// into tetrahedra, a scalar given in closed form, and a spec whose camera
// frames it. Everything a test asserts about is known from these formulas.
#pragma once

#include <array>
#include <functional>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/tet_mesh.h"
#include "spec/spec.h"

namespace vkvr::testing {

// The cube [0, n]^3 of n^3 unit cubes, each split into the six Kuhn tets
// around its main diagonal (conforming), positively oriented, scalar(p) at
// the vertices, scaled by `scale` and shifted by `origin`.
inline Volume kuhnBox(int n, const std::function<double(const glm::dvec3&)>& scalar, double scale = 1.0,
                      const glm::dvec3& origin = glm::dvec3(0.0)) {
  Volume v;
  auto index = [n](int i, int j, int k) { return int32_t((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) v.mesh.points.push_back(origin + scale * glm::dvec3(i, j, k));
  static constexpr std::array<std::array<int, 3>, 6> kOrders = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& order : kOrders) {
          std::array<int, 3> c = {i, j, k};
          std::array<int32_t, 4> tet;
          tet[0] = index(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[size_t(order[size_t(s)])];
            tet[size_t(s) + 1] = index(c[0], c[1], c[2]);
          }
          const auto& p = v.mesh.points;
          const double vol = glm::dot(glm::cross(p[tet[1]] - p[tet[0]], p[tet[2]] - p[tet[0]]), p[tet[3]] - p[tet[0]]);
          if (vol < 0) std::swap(tet[2], tet[3]);
          v.mesh.tets.push_back(tet);
        }
  for (const auto& p : v.mesh.points) v.scalar.push_back(scalar(p));
  v.location = FieldLocation::Vertex;
  return v;
}

// An orthographic spec looking from `direction` at `target`, the window
// [-half, half]^2, width x height pixels, pixel centres, top-left origin.
inline Spec orthographicSpec(const glm::dvec3& target, const glm::dvec3& direction, double half, int width,
                             int height, const glm::dvec3& up = {0, 1, 0}) {
  Spec spec;
  spec.view.projection = Projection::Orthographic;
  spec.view.look_at = target;
  spec.view.eye = target + 10.0 * glm::normalize(direction);
  spec.view.up = up;
  spec.view.left = spec.view.bottom = -half;
  spec.view.right = spec.view.top = half;
  spec.view.near = 0.01;
  spec.view.far = 100.0;
  spec.image.width = width;
  spec.image.height = height;
  return spec;
}

}  // namespace vkvr::testing
