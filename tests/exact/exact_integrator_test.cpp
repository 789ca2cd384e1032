// The exact integrator against independent answers:
//  - closed forms: a homogeneous slab, and any mesh under a constant transfer
//    function, where the pixel is c (1 - e^{-tau L}) + bg e^{-tau L} with L the
//    chord length computed here from the geometry;
//  - a brute-force reference written here: no adjacency, no boundary grid, no
//    closed forms. The ray's breakpoints (every tet's entry and exit, found by
//    barycentric clipping against every tet, and the points where the linear
//    scalar crosses a table entry) cut it into intervals on which the integrand
//    is smooth; each is marched with the midpoint rule, the medium located at
//    every sample by barycentric coordinates over all tets, and Richardson
//    extrapolation (N, 2N) lifts it to fourth order. The reference checks its
//    own convergence ((N, 2N) vs (2N, 4N)) before it is trusted.
//    Lattices under trilinear interpolation (written as legacy VTK files and
//    loaded as the CLI loads them) join it with code of their own: the
//    medium by inverting the placement, locating the cell by binary search
//    and interpolating the eight corners; the ray cut at every wall it
//    crosses and, between walls, wherever sampling and bisection find the
//    scalar crossing a table entry;
//  - for lattices whose field is linear, the tet split of the same file: the
//    interpolants agree, so the images must (to 1e-7).
#include "exact/exact_integrator.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <random>
#include <string>

#include "camera/camera.h"
#include "mesh/mesh_test_util.h"
#include "spec/spec.h"
#include "transfer/transfer_function.h"
#include "util/error.h"

namespace vkvr {
namespace {

// ---- meshes built in the test ---------------------------------------------

struct MeshBuilder {
  TetMesh mesh;
  std::vector<double> scalar;

  // n cubes per axis over [lo, hi], each split into the 6 Kuhn tets around its
  // main diagonal (the same split in every cube, so the mesh is conforming).
  // keep(i, j, k) drops cubes; jitter moves interior vertices.
  void grid(glm::ivec3 n, glm::dvec3 lo, glm::dvec3 hi, const std::function<double(glm::dvec3)>& field,
            double jitter = 0, const std::function<bool(int, int, int)>& keep = nullptr, unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const int base = int(mesh.points.size());
    auto id = [&](int i, int j, int k) { return base + i + (n.x + 1) * (j + (n.y + 1) * k); };
    const glm::dvec3 h = (hi - lo) / glm::dvec3(n);
    for (int k = 0; k <= n.z; ++k)
      for (int j = 0; j <= n.y; ++j)
        for (int i = 0; i <= n.x; ++i) {
          glm::dvec3 p = lo + h * glm::dvec3(i, j, k);
          const bool interior = i > 0 && j > 0 && k > 0 && i < n.x && j < n.y && k < n.z;
          if (interior) p += jitter * h * glm::dvec3(u(rng), u(rng), u(rng));
          mesh.points.push_back(p);
          scalar.push_back(field(p));
        }
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < n.z; ++k)
      for (int j = 0; j < n.y; ++j)
        for (int i = 0; i < n.x; ++i) {
          if (keep && !keep(i, j, k)) continue;
          for (const auto& p : perms) {
            glm::ivec3 c(i, j, k);
            std::array<int32_t, 4> t;
            t[0] = id(c.x, c.y, c.z);
            for (int s = 0; s < 3; ++s) {
              c[p[s]] += 1;
              t[size_t(s) + 1] = id(c.x, c.y, c.z);
            }
            addTet(t);
          }
        }
  }
  void addTet(std::array<int32_t, 4> t) {
    const auto& P = mesh.points;
    if (signedVolume(P[size_t(t[0])], P[size_t(t[1])], P[size_t(t[2])], P[size_t(t[3])]) < 0) std::swap(t[2], t[3]);
    mesh.tets.push_back(t);
  }
  Volume volume(FieldLocation location = FieldLocation::Vertex) const {
    Volume v;
    v.mesh = mesh;
    v.location = location;
    if (location == FieldLocation::Vertex) {
      v.scalar = scalar;
    } else {  // cell data: the field at each tet's centroid
      for (const auto& t : mesh.tets) {
        double s = 0;
        for (int32_t i : t) s += scalar[size_t(i)];
        v.scalar.push_back(s / 4);
      }
    }
    v.topology = buildTopology(v.mesh);
    return v;
  }
};

// ---- scenes ---------------------------------------------------------------

Spec baseSpec(int w = 12, int h = 10) {
  Spec s;
  s.view.eye = {0.3, 0.2, 5};
  s.view.look_at = {0, 0, 0};
  s.view.up = {0, 1, 0};
  s.view.left = -1.2;
  s.view.right = 1.2;
  s.view.bottom = -1;
  s.view.top = 1;
  s.view.near = 0.5;
  s.view.far = 20;
  s.image.width = w;
  s.image.height = h;
  s.background.color = {0.1, 0.2, 0.3};
  return s;
}

// A discontinuous table: a ramp, a jump, another ramp, and values outside.
TransferFunctionSpec discontinuousTable() {
  TransferFunctionSpec t;
  t.points = {{-0.5, {0.9, 0.1, 0.2}, 0.3},
              {0.1, {0.2, 0.8, 0.4}, 1.5},
              {0.1, {0.6, 0.3, 0.9}, 0.2},
              {0.6, {0.1, 0.5, 0.7}, 2.5},
              {1.2, {0.7, 0.7, 0.1}, 0.8}};
  return t;
}

ImageRGBA render(const Spec& spec, const std::vector<Volume>& volumes, int threads = 2) {
  ExactOptions o;
  o.threads = threads;
  return renderExact(spec, volumes, o);
}

// ---- the brute-force reference --------------------------------------------

class BruteForce {
 public:
  BruteForce(const Spec& spec, const std::vector<Volume>& volumes)
      : spec_(spec), volumes_(volumes), tf_(spec.transfer_function) {
    for (const Volume& v : volumes) {
      latticeFromWorld_.push_back(glm::inverse(v.worldFromLattice));
      std::vector<Tet> tets;
      for (size_t t = 0; t < v.mesh.tets.size(); ++t) {
        const auto& id = v.mesh.tets[t];
        const glm::dvec3 p0 = v.mesh.points[size_t(id[0])];
        const glm::dmat3 m(v.mesh.points[size_t(id[1])] - p0, v.mesh.points[size_t(id[2])] - p0,
                           v.mesh.points[size_t(id[3])] - p0);
        tets.push_back({p0, glm::inverse(m), t});
      }
      tets_.push_back(std::move(tets));
    }
  }

  // RGBA of stored pixel (i, j), one ray at its sample point.
  glm::dvec4 pixel(int i, int j) const {
    const Camera cam(spec_.view, spec_.image);
    const glm::dvec2 p = cam.samplePosition(i, j);
    const Ray ray = cam.rayThrough(p.x, p.y);
    const glm::dvec3 bg = backgroundColor(spec_.background, i, j);
    const std::vector<double> cuts = breakpoints(ray);
    const glm::dvec4 r1 = march(ray, cuts, bg, 16), r2 = march(ray, cuts, bg, 32), r4 = march(ray, cuts, bg, 64);
    const glm::dvec4 e1 = (4.0 * r2 - r1) / 3.0, e2 = (4.0 * r4 - r2) / 3.0;
    for (int c = 0; c < 4; ++c) EXPECT_LT(std::fabs(e1[c] - e2[c]), 1e-7) << "reference not converged";
    return e2;
  }

 private:
  struct Tet {
    glm::dvec3 p0;
    glm::dmat3 inv;
    size_t index;
  };
  glm::dvec4 bary(const Tet& t, const glm::dvec3& x) const {
    const glm::dvec3 l = t.inv * (x - t.p0);
    return {1 - l.x - l.y - l.z, l.x, l.y, l.z};
  }

  // The scalar of lattice volume v at world point x, if x is in its box.
  std::optional<double> latticeScalar(size_t v, const glm::dvec3& x) const {
    const Volume& vol = volumes_[v];
    const RegularGrid& g = *vol.lattice;
    const glm::dvec3 q = glm::dvec3(latticeFromWorld_[v] * glm::dvec4(x, 1));
    int cell[3];
    double u[3];
    for (int a = 0; a < 3; ++a) {
      const std::vector<double>& c = g.coords[size_t(a)];
      if (!(q[a] >= c.front() && q[a] <= c.back())) return std::nullopt;
      const int i = std::clamp(int(std::upper_bound(c.begin(), c.end(), q[a]) - c.begin()) - 1, 0, int(c.size()) - 2);
      cell[a] = i;
      u[a] = (q[a] - c[size_t(i)]) / (c[size_t(i) + 1] - c[size_t(i)]);
    }
    const int64_t nx = g.dims[0], ny = g.dims[1];
    if (vol.location == FieldLocation::Cell)
      return vol.scalar[size_t(cell[0] + (nx - 1) * (cell[1] + (ny - 1) * int64_t(cell[2])))];
    double s = 0;
    for (int di = 0; di < 2; ++di)
      for (int dj = 0; dj < 2; ++dj)
        for (int dk = 0; dk < 2; ++dk) {
          const double w = (di ? u[0] : 1 - u[0]) * (dj ? u[1] : 1 - u[1]) * (dk ? u[2] : 1 - u[2]);
          s += w * vol.scalar[size_t(cell[0] + di + nx * (cell[1] + dj + ny * int64_t(cell[2] + dk)))];
        }
    return s;
  }

  // Where the ray crosses lattice v's walls and, between them, its table entries.
  void latticeBreakpoints(size_t v, const Ray& ray, std::vector<double>& cuts) const {
    const RegularGrid& g = *volumes_[v].lattice;
    const glm::dvec3 o = glm::dvec3(latticeFromWorld_[v] * glm::dvec4(ray.origin, 1));
    const glm::dvec3 d = glm::dvec3(latticeFromWorld_[v] * glm::dvec4(ray.direction, 0));
    std::vector<double> walls;
    for (int a = 0; a < 3; ++a)
      if (d[a] != 0)
        for (double c : g.coords[size_t(a)]) walls.push_back((c - o[a]) / d[a]);
    std::sort(walls.begin(), walls.end());
    cuts.insert(cuts.end(), walls.begin(), walls.end());
    if (volumes_[v].location == FieldLocation::Cell) return;
    for (size_t w = 0; w + 1 < walls.size(); ++w) {
      const int n = 256;
      const double a = walls[w], b = walls[w + 1], h = (b - a) / n;
      const glm::dvec3 mid = ray.origin + 0.5 * (a + b) * ray.direction;
      if (!(h > 0) || !latticeScalar(v, mid)) continue;
      auto sAt = [&](double t) { return *latticeScalar(v, ray.origin + t * ray.direction); };
      for (const TransferPoint& e : spec_.transfer_function.points) {
        double t0 = a + 1e-9 * h, f0 = sAt(t0) - e.s;
        for (int i = 1; i <= n; ++i) {
          const double t1 = i == n ? b - 1e-9 * h : a + i * h, f1 = sAt(t1) - e.s;
          if ((f0 < 0) != (f1 < 0)) {
            double lo = t0, hi = t1;
            for (int it = 0; it < 80; ++it) {
              const double m = 0.5 * (lo + hi);
              ((sAt(m) - e.s < 0) == (f0 < 0) ? lo : hi) = m;
            }
            cuts.push_back(0.5 * (lo + hi));
          }
          t0 = t1;
          f0 = f1;
        }
      }
    }
  }

  std::vector<double> breakpoints(const Ray& ray) const {
    std::vector<double> cuts = {ray.tMin, ray.tMax};
    for (size_t v = 0; v < volumes_.size(); ++v) {
      if (volumes_[v].trilinear()) latticeBreakpoints(v, ray, cuts);
      for (const Tet& t : tets_[v]) {
        // lambda(t) = a + b t for each barycentric coordinate; inside where all >= 0.
        const glm::dvec4 a = bary(t, ray.origin), b = bary(t, ray.origin + ray.direction) - a;
        double lo = -INFINITY, hi = INFINITY;
        for (int k = 0; k < 4; ++k) {
          if (b[k] == 0) {
            if (a[k] < 0) lo = INFINITY;
            continue;
          }
          const double r = -a[k] / b[k];
          if (b[k] > 0) lo = std::max(lo, r);
          else hi = std::min(hi, r);
        }
        if (!(lo < hi)) continue;
        cuts.push_back(lo);
        cuts.push_back(hi);
        if (volumes_[v].location == FieldLocation::Cell) continue;
        // The scalar along the ray in this tet, s(t) = s(lo) + ds (t - lo).
        const auto& id = volumes_[v].mesh.tets[t.index];
        auto sAt = [&](double tt) {
          const glm::dvec4 l = a + tt * b;
          double s = 0;
          for (int k = 0; k < 4; ++k) s += l[k] * volumes_[v].scalar[size_t(id[size_t(k)])];
          return s;
        };
        const double s0 = sAt(lo), s1 = sAt(hi);
        for (const TransferPoint& e : spec_.transfer_function.points)
          if ((e.s - s0) * (e.s - s1) < 0) cuts.push_back(lo + (hi - lo) * (e.s - s0) / (s1 - s0));
      }
    }
    std::sort(cuts.begin(), cuts.end());
    std::vector<double> inside;
    for (double c : cuts)
      if (c >= ray.tMin && c <= ray.tMax) inside.push_back(c);
    return inside;
  }

  // Extinction and glow at a point: every volume's containing tet adds.
  void medium(const glm::dvec3& x, double& tau, glm::dvec3& glow) const {
    tau = 0;
    glow = glm::dvec3(0);
    auto add = [&](double s) {
      const TransferSample m = tf_.evaluate(s);
      tau += m.extinction;
      glow += spec_.optical_model.glow == Glow::WilliamsMax ? m.color * m.extinction : m.color;
    };
    for (size_t v = 0; v < volumes_.size(); ++v) {
      if (volumes_[v].trilinear()) {
        if (const std::optional<double> s = latticeScalar(v, x)) add(*s);
        continue;
      }
      for (const Tet& t : tets_[v]) {
        const glm::dvec4 l = bary(t, x);
        if (l.x < 0 || l.y < 0 || l.z < 0 || l.w < 0) continue;
        const Volume& vol = volumes_[v];
        double s = 0;
        if (vol.location == FieldLocation::Cell) {
          s = vol.scalar[t.index];
        } else {
          for (int k = 0; k < 4; ++k) s += l[k] * vol.scalar[size_t(vol.mesh.tets[t.index][size_t(k)])];
        }
        add(s);
        break;  // a volume's tets do not overlap
      }
    }
  }

  glm::dvec4 march(const Ray& ray, const std::vector<double>& cuts, const glm::dvec3& bg, int n) const {
    const OpticalModel model = spec_.optical_model.model;
    glm::dvec3 emitted(0);
    double transmittance = 1;
    for (size_t c = 0; c + 1 < cuts.size(); ++c) {
      const double h = (cuts[c + 1] - cuts[c]) / n;
      if (h <= 0) continue;
      for (int k = 0; k < n; ++k) {
        double tau;
        glm::dvec3 glow;
        medium(ray.origin + (cuts[c] + (k + 0.5) * h) * ray.direction, tau, glow);
        const double att = model == OpticalModel::EmissionOnly ? 0 : tau;
        if (model != OpticalModel::AbsorptionOnly) emitted += transmittance * std::exp(-att * h / 2) * h * glow;
        transmittance *= std::exp(-att * h);
      }
    }
    return {emitted + transmittance * bg, 1 - transmittance};
  }

  const Spec& spec_;
  const std::vector<Volume>& volumes_;
  TransferFunction tf_;
  std::vector<std::vector<Tet>> tets_;
  std::vector<glm::dmat4> latticeFromWorld_;
};

double maxDifference(const ImageRGBA& image, const BruteForce& ref) {
  double worst = 0;
  for (int j = 0; j < image.height; ++j)
    for (int i = 0; i < image.width; ++i) {
      const glm::dvec4 r = ref.pixel(i, j);
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::fabs(double(image.at(i, j)[c]) - r[c]));
    }
  return worst;
}

double smoothField(glm::dvec3 p) { return 0.4 + 0.5 * std::sin(1.7 * p.x + 0.3) * std::cos(1.3 * p.y) + 0.3 * p.z; }

// Sampled on a lattice, its cells' interpolants have xy, yz, xz and xyz terms.
double trilinearField(glm::dvec3 p) {
  return smoothField(p) + 0.6 * p.x * p.y - 0.5 * p.y * p.z + 0.9 * p.x * p.y * p.z;
}

// ---- lattices written as legacy VTK files -----------------------------------

// A lattice with a vertex field "s" (the field at the samples) and a cell
// field "c" (the field at the cell centres), written as RECTILINEAR_GRID, or
// as STRUCTURED_POINTS when `uniform` (equally spaced coordinates).
struct LatticeFile {
  std::array<std::vector<double>, 3> coords;
  std::function<double(glm::dvec3)> field = trilinearField;
  bool uniform = false;

  std::filesystem::path write(const std::string& name) const {
    const size_t nx = coords[0].size(), ny = coords[1].size(), nz = coords[2].size();
    std::string t = "# vtk DataFile Version 3.0\nvkvr test lattice\nASCII\n";
    char buf[64];
    auto num = [&](double v) {
      std::snprintf(buf, sizeof buf, "%.17g ", v);
      t += buf;
    };
    if (uniform) {
      t += "DATASET STRUCTURED_POINTS\nDIMENSIONS " + std::to_string(nx) + " " + std::to_string(ny) + " " +
           std::to_string(nz) + "\nORIGIN ";
      for (const auto& c : coords) num(c[0]);
      t += "\nSPACING ";
      for (const auto& c : coords) num(c[1] - c[0]);
      t += "\n";
    } else {
      t += "DATASET RECTILINEAR_GRID\nDIMENSIONS " + std::to_string(nx) + " " + std::to_string(ny) + " " +
           std::to_string(nz) + "\n";
      for (int a = 0; a < 3; ++a) {
        t += std::string(1, char('X' + a)) + "_COORDINATES " + std::to_string(coords[size_t(a)].size()) + " double\n";
        for (double c : coords[size_t(a)]) num(c);
        t += "\n";
      }
    }
    t += "POINT_DATA " + std::to_string(nx * ny * nz) + "\nSCALARS s double 1\nLOOKUP_TABLE default\n";
    for (size_t k = 0; k < nz; ++k)
      for (size_t j = 0; j < ny; ++j)
        for (size_t i = 0; i < nx; ++i) num(field({coords[0][i], coords[1][j], coords[2][k]}));
    t += "\nCELL_DATA " + std::to_string((nx - 1) * (ny - 1) * (nz - 1)) + "\nSCALARS c double 1\nLOOKUP_TABLE default\n";
    for (size_t k = 0; k + 1 < nz; ++k)
      for (size_t j = 0; j + 1 < ny; ++j)
        for (size_t i = 0; i + 1 < nx; ++i)
          num(field(0.5 * glm::dvec3(coords[0][i] + coords[0][i + 1], coords[1][j] + coords[1][j + 1],
                                     coords[2][k] + coords[2][k + 1])));
    t += "\n";
    return test::writeTemp(name, t);
  }
};

struct GridOptions {
  std::string interpolation = "trilinear";
  FieldLocation location = FieldLocation::Vertex;
  glm::dmat4 transform{1.0};
  std::vector<MirrorSpec> symmetry;
};

// The file's volumes, loaded as `vkvr render` loads a spec's grids.
std::vector<Volume> loadGrid(const std::filesystem::path& file, const GridOptions& o) {
  GridSpec g;
  g.path = file;
  g.format = "vtk";
  g.location = o.location;
  g.field = o.location == FieldLocation::Vertex ? "s" : "c";
  g.interpolation = o.interpolation;
  g.transform = o.transform;
  g.symmetry = o.symmetry;
  Spec spec;
  spec.source = "test_spec.json";
  spec.dataset.grids = {g};
  return loadVolumes(spec);
}

// Rectilinear (unequal) spacing over about the same box as the tet meshes.
LatticeFile coarseLattice() {
  LatticeFile f;
  f.coords = {{{-0.9, -0.3, 0.35, 0.9}, {-0.8, -0.1, 0.8}, {-0.7, -0.2, 0.3, 0.7}}};
  return f;
}

void append(std::vector<Volume>& to, std::vector<Volume> from) {
  for (Volume& v : from) to.push_back(std::move(v));
}

// ---- closed forms ---------------------------------------------------------

struct SlabCase {
  Projection projection;
  Glow glow;
  SamplePoint sample;
  int samplesPerPixel;
  ImageOrigin origin;
};

class HomogeneousSlab : public testing::TestWithParam<SlabCase> {};

// A slab |z| <= 0.5 wider than the view, constant table: along a ray with
// direction d the path length is 1 / |d_z|, so every sample of a pixel has
//   I = c (1 - e^{-tau L}) + bg e^{-tau L} (williams_max, c = kappa),
//   I = (g / tau)(1 - e^{-tau L}) + bg e^{-tau L} (wilhelms_van_gelder).
TEST_P(HomogeneousSlab, EveryPixelIsTheClosedForm) {
  const SlabCase c = GetParam();
  Spec spec = baseSpec(9, 7);
  spec.view.projection = c.projection;
  spec.view.eye = {0, 0, 5};
  spec.view.view_plane_distance = 4;
  spec.optical_model.glow = c.glow;
  spec.image.sample = c.sample;
  spec.image.samples_per_pixel = c.samplesPerPixel;
  spec.image.origin = c.origin;
  spec.background.type = BackgroundType::Checkerboard;
  spec.background.square_size = 2;
  const double tau = 1.3;
  const glm::dvec3 color(0.8, 0.4, 0.2);
  spec.transfer_function.points = {{0.0, color, tau}};
  MeshBuilder b;
  b.grid({6, 6, 2}, {-3, -3, -0.5}, {3, 3, 0.5}, smoothField);
  const ImageRGBA image = render(spec, {b.volume()});
  const Camera cam(spec.view, spec.image);
  const int n = c.samplesPerPixel;
  double worst = 0;
  for (int j = 0; j < image.height; ++j)
    for (int i = 0; i < image.width; ++i) {
      const glm::dvec3 bg = backgroundColor(spec.background, i, j);
      glm::dvec3 rgb(0);
      double alpha = 0;
      const glm::dvec2 p = cam.samplePosition(i, j);
      for (int sy = 0; sy < n; ++sy)
        for (int sx = 0; sx < n; ++sx) {
          const double px = n == 1 ? p.x : p.x - 0.5 + (sx + 0.5) / n, py = n == 1 ? p.y : p.y - 0.5 + (sy + 0.5) / n;
          const double len = 1 / std::fabs(cam.rayThrough(px, py).direction.z);
          const double t = std::exp(-tau * len);
          const glm::dvec3 glowTerm = c.glow == Glow::WilliamsMax ? color : color / tau;
          rgb += glowTerm * (1 - t) + bg * t;
          alpha += 1 - t;
        }
      rgb /= n * n;
      alpha /= n * n;
      for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::fabs(image.at(i, j)[ch] - rgb[ch]));
      worst = std::max(worst, std::fabs(image.at(i, j)[3] - alpha));
    }
  EXPECT_LT(worst, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Options, HomogeneousSlab,
    testing::Values(SlabCase{Projection::Orthographic, Glow::WilliamsMax, SamplePoint::Center, 1, ImageOrigin::TopLeft},
                    SlabCase{Projection::Perspective, Glow::WilliamsMax, SamplePoint::Center, 1, ImageOrigin::TopLeft},
                    SlabCase{Projection::Perspective, Glow::WilhelmsVanGelder, SamplePoint::Corner, 1,
                             ImageOrigin::BottomLeft},
                    SlabCase{Projection::Orthographic, Glow::WilhelmsVanGelder, SamplePoint::Center, 3,
                             ImageOrigin::TopLeft},
                    SlabCase{Projection::Perspective, Glow::WilliamsMax, SamplePoint::Corner, 2,
                             ImageOrigin::BottomLeft}),
    [](const testing::TestParamInfo<SlabCase>& info) {
      const SlabCase& c = info.param;
      return std::string(c.projection == Projection::Perspective ? "perspective" : "orthographic") + "_" +
             (c.glow == Glow::WilliamsMax ? "williamsMax" : "wilhelmsVanGelder") + "_" +
             (c.sample == SamplePoint::Center ? "center" : "corner") + "_spp" + std::to_string(c.samplesPerPixel) +
             (c.origin == ImageOrigin::BottomLeft ? "_bottomLeft" : "_topLeft");
    });

// Rays exactly through grid edges and vertices (an axis-aligned grid seen
// along an axis, pixel centres on the grid lines): a leak or a double count
// at an edge would show as a wrong pixel.
TEST(ExactIntegrator, RaysThroughEdgesAndVerticesAreNeitherLostNorCountedTwice) {
  Spec spec = baseSpec(9, 9);
  spec.view.eye = {0, 0, 5};
  spec.view.left = spec.view.bottom = -1.125;
  spec.view.right = spec.view.top = 1.125;  // pixel centres at multiples of 0.25
  spec.view.view_plane_distance = 8;         // perspective rays stay inside the slab's footprint
  const double tau = 0.7;
  spec.transfer_function.points = {{0.0, {1, 1, 1}, tau}};
  MeshBuilder b;
  b.grid({8, 8, 3}, {-1, -1, -0.75}, {1, 1, 0.75}, smoothField);
  for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
    spec.view.projection = proj;
    const ImageRGBA image = render(spec, {b.volume()});
    const Camera cam(spec.view, spec.image);
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i) {
        const glm::dvec2 p = cam.samplePosition(i, j);
        const glm::dvec3 d = cam.rayThrough(p.x, p.y).direction;
        const double t = std::exp(-tau * 1.5 / std::fabs(d.z));
        // The ray stays inside the slab's footprint for every pixel here.
        EXPECT_NEAR(image.at(i, j)[3], 1 - t, 1e-6) << "pixel " << i << "," << j;
        EXPECT_NEAR(image.at(i, j)[0], (1 - t) + 0.1 * t, 1e-6) << "pixel " << i << "," << j;
      }
  }
}

// A non-conforming mesh: a fine block under a coarse one, touching at z = 0
// without sharing vertices, so every interface face of one block hangs over
// several of the other's (as in VTK's post.vtk). A ray leaves the lower block
// and re-enters the upper one at the same depth, computed from different
// triangles, which can differ by a few ulps; none of it may be lost.
TEST(ExactIntegrator, RaysCrossingHangingFacesAreNotLost) {
  Spec spec = baseSpec(40, 36);
  spec.view.eye = {1.1, 0.7, 5};
  const double tau = 0.9;
  spec.transfer_function.points = {{0.0, {1, 1, 1}, tau}};
  MeshBuilder b;
  b.grid({7, 7, 2}, {-3, -3, -0.5}, {3, 3, 0}, smoothField);
  b.grid({3, 3, 1}, {-3, -3, 0}, {3, 3, 0.5}, smoothField);
  const ImageRGBA image = render(spec, {b.volume()});
  const Camera cam(spec.view, spec.image);
  double worst = 0;
  for (int j = 0; j < image.height; ++j)
    for (int i = 0; i < image.width; ++i) {
      const glm::dvec2 p = cam.samplePosition(i, j);
      const double t = std::exp(-tau * 1.0 / std::fabs(cam.rayThrough(p.x, p.y).direction.z));
      worst = std::max(worst, std::fabs(image.at(i, j)[3] - (1 - t)));
    }
  EXPECT_LT(worst, 1e-6);
}

// Constant table on a rotated, jittered-free cube: the chord length through
// the cube comes from the slab method in the cube's own frame.
TEST(ExactIntegrator, ConstantTransferFunctionGivesTheChordLengthClosedForm) {
  Spec spec = baseSpec(16, 14);
  spec.view.projection = Projection::Perspective;
  spec.view.view_plane_distance = 4;
  const double tau = 2.1;
  const glm::dvec3 kappa(0.3, 0.6, 0.9);
  spec.transfer_function.points = {{0.0, kappa, tau}};
  MeshBuilder b;
  b.grid({3, 3, 3}, {-0.6, -0.6, -0.6}, {0.6, 0.6, 0.6}, smoothField);
  const glm::dmat3 rot = glm::dmat3(glm::rotate(glm::dmat4(1), 0.5, glm::normalize(glm::dvec3(1, 2, 0.5))));
  for (auto& p : b.mesh.points) p = rot * p;
  const ImageRGBA image = render(spec, {b.volume()});
  const Camera cam(spec.view, spec.image);
  double worst = 0;
  for (int j = 0; j < image.height; ++j)
    for (int i = 0; i < image.width; ++i) {
      const glm::dvec2 px = cam.samplePosition(i, j);
      const Ray r = cam.rayThrough(px.x, px.y);
      const glm::dvec3 o = glm::transpose(rot) * r.origin, d = glm::transpose(rot) * r.direction;
      double lo = -INFINITY, hi = INFINITY;
      for (int a = 0; a < 3; ++a) {
        const double t0 = (-0.6 - o[a]) / d[a], t1 = (0.6 - o[a]) / d[a];
        lo = std::max(lo, std::min(t0, t1));
        hi = std::min(hi, std::max(t0, t1));
      }
      const double len = std::max(0.0, hi - lo), t = std::exp(-tau * len);
      const glm::dvec3 want = kappa * (1 - t) + spec.background.color * t;
      for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::fabs(image.at(i, j)[ch] - want[ch]));
    }
  EXPECT_LT(worst, 1e-6);
}

// ---- brute force ------------------------------------------------------------

struct BruteCase {
  std::string name;
  std::function<void(Spec&, std::vector<Volume>&)> build;
};

class AgainstBruteForce : public testing::TestWithParam<BruteCase> {};

TEST_P(AgainstBruteForce, MaxAbsoluteErrorPerChannelBelow1e6) {
  Spec spec = baseSpec();
  spec.transfer_function = discontinuousTable();
  std::vector<Volume> volumes;
  GetParam().build(spec, volumes);
  const ImageRGBA image = render(spec, volumes);
  const double worst = maxDifference(image, BruteForce(spec, volumes));
  std::printf("%s: max abs difference %.3g\n", GetParam().name.c_str(), worst);
  EXPECT_LT(worst, 1e-6);
}

// Every scene under each option, around a builder of its volumes (the
// names get the prefix: "orthographic", or "trilinearOrthographic").
std::vector<BruteCase> underEveryOption(const std::string& prefix,
                                        const std::function<void(Spec&, std::vector<Volume>&)>& build) {
  auto name = [&](const std::string& n) {
    return prefix.empty() ? n : prefix + char(std::toupper(static_cast<unsigned char>(n[0]))) + n.substr(1);
  };
  return {
      {name("orthographic"), build},
      {name("perspective"),
       [=](Spec& s, std::vector<Volume>& v) {
         s.view.projection = Projection::Perspective;
         s.view.view_plane_distance = 3.5;
         build(s, v);
       }},
      {name("wilhelmsVanGelder"),
       [=](Spec& s, std::vector<Volume>& v) {
         s.optical_model.glow = Glow::WilhelmsVanGelder;
         build(s, v);
       }},
      {name("emissionOnly"),
       [=](Spec& s, std::vector<Volume>& v) {
         s.optical_model.model = OpticalModel::EmissionOnly;
         build(s, v);
       }},
      {name("absorptionOnly"),
       [=](Spec& s, std::vector<Volume>& v) {
         s.optical_model.model = OpticalModel::AbsorptionOnly;
         build(s, v);
       }},
      {name("nearAndFarClipInside"),
       [=](Spec& s, std::vector<Volume>& v) {
         s.view.projection = Projection::Perspective;
         s.view.view_plane_distance = 3.5;
         s.view.near = 4.6;
         s.view.far = 5.3;
         build(s, v);
       }},
      {name("eyeInside"),
       [=](Spec& s, std::vector<Volume>& v) {
         s.view.projection = Projection::Perspective;
         s.view.eye = {0.05, 0.1, 0.2};
         s.view.look_at = {0, 0, -1};
         s.view.near = 0.05;
         s.view.view_plane_distance = 1;
         build(s, v);
       }},
  };
}

std::vector<BruteCase> bruteCases() {
  std::vector<BruteCase> cases = underEveryOption("", [](Spec&, std::vector<Volume>& v) {
    MeshBuilder b;
    b.grid({3, 3, 3}, {-0.9, -0.8, -0.7}, {0.9, 0.8, 0.7}, smoothField, 0.25);
    v.push_back(b.volume());
  });
  std::vector<BruteCase> more = {
      {"cellData",
       [](Spec&, std::vector<Volume>& v) {
         MeshBuilder b;
         b.grid({3, 3, 3}, {-0.9, -0.8, -0.7}, {0.9, 0.8, 0.7}, smoothField, 0.25);
         v.push_back(b.volume(FieldLocation::Cell));
       }},
      {"nonConvexWithAHole",
       [](Spec& s, std::vector<Volume>& v) {
         s.view.eye = {0.8, 0.5, 5};
         MeshBuilder b;
         b.grid({4, 4, 3}, {-1, -1, -0.8}, {1, 1, 0.8}, smoothField, 0.2,
                [](int i, int j, int k) { return !((i == 1 || i == 2) && (j == 1 || j == 2)) || k == 0; });
         v.push_back(b.volume());
       }},
      {"duplicatedVerticesAtAnInternalInterface",
       [](Spec&, std::vector<Volume>& v) {
         MeshBuilder b;  // two blocks touching at x = 0 with their own vertices
         b.grid({2, 3, 3}, {-0.9, -0.8, -0.7}, {0, 0.8, 0.7}, smoothField, 0.2, nullptr, 3);
         b.grid({2, 3, 3}, {0, -0.8, -0.7}, {0.9, 0.8, 0.7}, smoothField, 0.2, nullptr, 4);
         v.push_back(b.volume());
       }},
      {"twoOverlappingGrids",
       [](Spec&, std::vector<Volume>& v) {
         MeshBuilder a, b;
         a.grid({3, 3, 2}, {-0.9, -0.8, -0.7}, {0.5, 0.6, 0.4}, smoothField, 0.2, nullptr, 5);
         b.grid({2, 3, 3}, {-0.3, -0.5, -0.3}, {0.9, 0.8, 0.7}, [](glm::dvec3 p) { return 0.9 - p.x * p.y; }, 0.2,
                nullptr, 6);
         v.push_back(a.volume());
         v.push_back(b.volume(FieldLocation::Cell));
       }},
  };
  cases.insert(cases.end(), more.begin(), more.end());
  return cases;
}

// The same scenes with a lattice under trilinear interpolation.
std::vector<BruteCase> trilinearCases() {
  auto lattice = [](Spec&, std::vector<Volume>& v) { append(v, loadGrid(coarseLattice().write("coarse.vtk"), {})); };
  auto rotated = [](Spec&, std::vector<Volume>& v) {
    GridOptions o;
    o.transform = glm::scale(glm::rotate(glm::dmat4(1), 0.6, glm::normalize(glm::dvec3(1, 2, 0.5))), glm::dvec3(0.8, 1.1, 0.9));
    o.transform[3] = glm::dvec4(0.1, -0.05, 0.2, 1);
    append(v, loadGrid(coarseLattice().write("rotated.vtk"), o));
  };
  std::vector<BruteCase> cases = underEveryOption("trilinear", lattice);
  std::vector<BruteCase> more = {
      {"trilinearCellData",
       [](Spec&, std::vector<Volume>& v) {
         GridOptions o;
         o.location = FieldLocation::Cell;
         append(v, loadGrid(coarseLattice().write("coarse.vtk"), o));
       }},
      {"trilinearRotatedScaledPerspective",
       [=](Spec& s, std::vector<Volume>& v) {
         s.view.projection = Projection::Perspective;
         s.view.view_plane_distance = 3.5;
         rotated(s, v);
       }},
      {"trilinearStructuredPointsMirrored",
       [](Spec&, std::vector<Volume>& v) {
         LatticeFile f;
         f.uniform = true;
         f.coords = {{{-0.9, -0.5, -0.1, 0.3}, {-0.8, -0.3, 0.2, 0.7}, {-0.7, -0.1, 0.5}}};
         GridOptions o;
         o.symmetry = {{0, 0.3}};  // the mirror image joins at x = 0.3
         append(v, loadGrid(f.write("uniform.vtk"), o));
       }},
      {"trilinearOverlapsATetMesh",
       [=](Spec& s, std::vector<Volume>& v) {
         lattice(s, v);
         MeshBuilder b;
         b.grid({2, 3, 3}, {-0.3, -0.5, -0.3}, {0.9, 0.8, 0.7}, [](glm::dvec3 p) { return 0.9 - p.x * p.y; }, 0.2,
                nullptr, 6);
         v.push_back(b.volume());
       }},
      {"trilinearOverlapsALatticeOfCellData",
       [=](Spec& s, std::vector<Volume>& v) {
         lattice(s, v);
         GridOptions o;
         o.location = FieldLocation::Cell;
         o.transform = glm::translate(glm::dmat4(1), glm::dvec3(0.35, 0.2, 0.1));
         append(v, loadGrid(coarseLattice().write("coarse.vtk"), o));
       }},
  };
  cases.insert(cases.end(), more.begin(), more.end());
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Trilinear, AgainstBruteForce, testing::ValuesIn(trilinearCases()),
                         [](const testing::TestParamInfo<BruteCase>& info) { return info.param.name; });

INSTANTIATE_TEST_SUITE_P(Scenes, AgainstBruteForce, testing::ValuesIn(bruteCases()),
                         [](const testing::TestParamInfo<BruteCase>& info) { return info.param.name; });

// ---- trilinear lattices: closed forms -----------------------------------------

// A field linear in file space is linear under trilinear interpolation too,
// and the conforming tet split reproduces it exactly: the image of the
// lattice must equal the image of its tet split (same file, interpolation
// "linear"), whatever the options.
struct SplitCase {
  std::string name;
  std::function<void(Spec&, LatticeFile&, GridOptions&)> setup;
};

class TrilinearEqualsTheTetSplit : public testing::TestWithParam<SplitCase> {};

TEST_P(TrilinearEqualsTheTetSplit, ForAFieldLinearOnTheLattice) {
  Spec spec = baseSpec(16, 13);
  spec.transfer_function = discontinuousTable();
  LatticeFile file;
  file.coords = {{{-0.9, -0.55, -0.1, 0.2, 0.6, 0.9}, {-0.8, -0.2, 0.3, 0.8}, {-0.7, -0.4, 0.0, 0.25, 0.45, 0.7}}};
  file.field = [](glm::dvec3 p) { return 0.35 + 0.5 * p.x - 0.3 * p.y + 0.4 * p.z; };
  GridOptions options;
  GetParam().setup(spec, file, options);
  const std::filesystem::path path = file.write("linear_" + GetParam().name + ".vtk");
  const std::vector<Volume> trilinear = loadGrid(path, options);
  options.interpolation = "linear";
  const std::vector<Volume> split = loadGrid(path, options);
  ASSERT_TRUE(trilinear[0].trilinear());
  ASSERT_FALSE(split[0].trilinear());
  const ImageRGBA a = render(spec, trilinear), b = render(spec, split);
  const glm::dvec4 background(spec.background.color, 0.0);
  double worst = 0, seen = 0;  // seen: how far the image is from the bare background
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    worst = std::max(worst, double(std::fabs(a.rgba[i] - b.rgba[i])));
    seen += std::fabs(a.rgba[i] - background[int(i % 4)]);
  }
  std::printf("%s: max abs difference %.3g\n", GetParam().name.c_str(), worst);
  EXPECT_GT(seen, 1.0) << "the volume is not in view";
  EXPECT_LE(worst, 1e-7);
}

std::vector<SplitCase> splitCases() {
  return {
      {"orthographic", [](Spec&, LatticeFile&, GridOptions&) {}},
      {"perspective",
       [](Spec& s, LatticeFile&, GridOptions&) {
         s.view.projection = Projection::Perspective;
         s.view.view_plane_distance = 3.5;
       }},
      {"wilhelmsVanGelder", [](Spec& s, LatticeFile&, GridOptions&) { s.optical_model.glow = Glow::WilhelmsVanGelder; }},
      {"emissionOnly", [](Spec& s, LatticeFile&, GridOptions&) { s.optical_model.model = OpticalModel::EmissionOnly; }},
      {"absorptionOnly",
       [](Spec& s, LatticeFile&, GridOptions&) { s.optical_model.model = OpticalModel::AbsorptionOnly; }},
      {"supersampledCornerBottomLeft",
       [](Spec& s, LatticeFile&, GridOptions&) {
         s.image.samples_per_pixel = 2;
         s.image.sample = SamplePoint::Corner;
         s.image.origin = ImageOrigin::BottomLeft;
       }},
      {"eyeInside",
       [](Spec& s, LatticeFile&, GridOptions&) {
         s.view.projection = Projection::Perspective;
         s.view.eye = {0.05, 0.1, 0.2};
         s.view.look_at = {0, 0, -1};
         s.view.near = 0.05;
         s.view.view_plane_distance = 1;
       }},
      {"nearAndFarInside",
       [](Spec& s, LatticeFile&, GridOptions&) {
         s.view.near = 4.6;
         s.view.far = 5.3;
       }},
      {"structuredPoints",
       [](Spec&, LatticeFile& f, GridOptions&) {
         f.uniform = true;
         f.coords = {{{-0.9, -0.45, 0.0, 0.45, 0.9}, {-0.8, -0.4, 0.0, 0.4, 0.8}, {-0.7, -0.35, 0.0, 0.35, 0.7}}};
       }},
      {"transformed",
       [](Spec&, LatticeFile&, GridOptions& o) {
         o.transform = glm::scale(glm::rotate(glm::dmat4(1), 0.4, glm::dvec3(0.2, 1, 0.3)), glm::dvec3(0.7, 0.9, 0.8));
       }},
      {"mirrored", [](Spec&, LatticeFile&, GridOptions& o) { o.symmetry = {{0, 0.9}}; }},
      {"cellData", [](Spec&, LatticeFile&, GridOptions& o) { o.location = FieldLocation::Cell; }},
  };
}

INSTANTIATE_TEST_SUITE_P(Options, TrilinearEqualsTheTetSplit, testing::ValuesIn(splitCases()),
                         [](const testing::TestParamInfo<SplitCase>& info) { return info.param.name; });

// Rays along the lattice's walls and through its lattice points (an
// axis-aligned lattice seen along z, pixel centres on the lattice lines, so
// every ray lies in a wall, most in two, and those meet a lattice point at
// every wall they cross) under a constant table: the pixel is the slab's
// closed form, so no cell is lost or counted twice.
TEST(ExactIntegrator, TrilinearRaysAlongWallsAndThroughLatticePoints) {
  Spec spec = baseSpec(9, 9);
  spec.view.eye = {0, 0, 5};
  spec.view.left = spec.view.bottom = -1.125;
  spec.view.right = spec.view.top = 1.125;  // pixel centres at multiples of 0.25
  spec.view.view_plane_distance = 8;
  const double tau = 0.7;
  spec.transfer_function.points = {{0.0, {1, 1, 1}, tau}};
  LatticeFile file;
  for (double x = -1; x <= 1; x += 0.25) file.coords[0].push_back(x);
  file.coords[1] = file.coords[0];
  file.coords[2] = {-0.75, -0.25, 0.0, 0.5, 0.75};
  for (FieldLocation location : {FieldLocation::Vertex, FieldLocation::Cell})
    for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
      spec.view.projection = proj;
      GridOptions o;
      o.location = location;
      const ImageRGBA image = render(spec, loadGrid(file.write("walls.vtk"), o));
      const Camera cam(spec.view, spec.image);
      for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 9; ++i) {
          const glm::dvec2 p = cam.samplePosition(i, j);
          const double t = std::exp(-tau * 1.5 / std::fabs(cam.rayThrough(p.x, p.y).direction.z));
          EXPECT_NEAR(image.at(i, j)[3], 1 - t, 1e-6) << "pixel " << i << "," << j;
          EXPECT_NEAR(image.at(i, j)[0], (1 - t) + 0.1 * t, 1e-6) << "pixel " << i << "," << j;
        }
    }
}

// The same rays through a genuinely trilinear field, discontinuous table,
// against the brute force (whose point location takes the cell above a wall,
// as the walk does; for cell data a ray in a wall sees that cell's value).
TEST(ExactIntegrator, TrilinearRaysAlongWallsMatchTheBruteForce) {
  Spec spec = baseSpec(9, 9);
  spec.view.eye = {0, 0, 5};
  spec.view.left = spec.view.bottom = -1.125;
  spec.view.right = spec.view.top = 1.125;
  spec.view.view_plane_distance = 8;
  spec.transfer_function = discontinuousTable();
  LatticeFile file;
  for (double x = -1; x <= 1; x += 0.5) file.coords[0].push_back(x);
  file.coords[1] = file.coords[0];
  file.coords[2] = {-0.75, -0.25, 0.5, 0.75};
  for (FieldLocation location : {FieldLocation::Vertex, FieldLocation::Cell})
    for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
      spec.view.projection = proj;
      GridOptions o;
      o.location = location;
      const std::vector<Volume> volumes = loadGrid(file.write("walls_field.vtk"), o);
      const double worst = maxDifference(render(spec, volumes), BruteForce(spec, volumes));
      EXPECT_LT(worst, 1e-6) << (location == FieldLocation::Cell ? "cell" : "vertex") << " data";
    }
}

// Cells on whose value range the table gives no extinction and no glow are
// stepped over, and the image is still the brute force's.
TEST(ExactIntegrator, TrilinearClearCellsAreSteppedOver) {
  Spec spec = baseSpec();
  spec.transfer_function.points = {{0.45, {0, 0, 0}, 0.0}, {0.8, {0.9, 0.6, 0.3}, 2.0}, {1.2, {0.2, 0.9, 0.5}, 1.0}};
  LatticeFile file;
  for (double x = -0.9; x <= 0.91; x += 0.15) file.coords[0].push_back(x);
  for (double y = -0.8; y <= 0.81; y += 0.2) file.coords[1].push_back(y);
  for (double z = -0.7; z <= 0.71; z += 0.175) file.coords[2].push_back(z);
  const std::vector<Volume> volumes = loadGrid(file.write("clear.vtk"), {});
  ExactOptions o;
  o.threads = 2;
  ExactStats stats;
  const ImageRGBA image = renderExact(spec, volumes, o, &stats);
  EXPECT_GT(stats.clearCells, stats.latticeCells / 10);
  EXPECT_LT(stats.clearCells, stats.latticeCells);
  EXPECT_LT(maxDifference(image, BruteForce(spec, volumes)), 1e-6);
}

// ---- determinism and refusals ----------------------------------------------

TEST(ExactIntegrator, SameBytesForAnyThreadCount) {
  Spec spec = baseSpec(37, 23);
  spec.transfer_function = discontinuousTable();
  spec.image.samples_per_pixel = 2;
  MeshBuilder b;
  b.grid({4, 4, 4}, {-0.9, -0.8, -0.7}, {0.9, 0.8, 0.7}, smoothField, 0.25);
  const std::vector<Volume> volumes = {b.volume()};
  const ImageRGBA one = render(spec, volumes, 1);
  for (int threads : {2, 3, 7}) {
    const ImageRGBA many = render(spec, volumes, threads);
    ASSERT_EQ(one.rgba.size(), many.rgba.size());
    EXPECT_EQ(std::memcmp(one.rgba.data(), many.rgba.data(), one.rgba.size() * sizeof(float)), 0)
        << threads << " threads";
  }
}

TEST(ExactIntegrator, TrilinearSameBytesForAnyThreadCount) {
  Spec spec = baseSpec(37, 23);
  spec.transfer_function = discontinuousTable();
  spec.image.samples_per_pixel = 2;
  std::vector<Volume> lattice = loadGrid(coarseLattice().write("coarse.vtk"), {});
  std::vector<Volume> overlap = lattice;
  MeshBuilder b;
  b.grid({3, 3, 3}, {-0.3, -0.5, -0.3}, {0.9, 0.8, 0.7}, smoothField, 0.2);
  overlap.push_back(b.volume());
  for (const std::vector<Volume>* volumes : {&lattice, &overlap}) {
    const ImageRGBA one = render(spec, *volumes, 1);
    for (int threads : {2, 3, 7}) {
      const ImageRGBA many = render(spec, *volumes, threads);
      ASSERT_EQ(one.rgba.size(), many.rgba.size());
      EXPECT_EQ(std::memcmp(one.rgba.data(), many.rgba.data(), one.rgba.size() * sizeof(float)), 0)
          << threads << " threads, " << volumes->size() << " volumes";
    }
  }
}

TEST(ExactIntegrator, EmptyViewShowsTheBackground) {
  Spec spec = baseSpec(5, 4);
  spec.transfer_function = discontinuousTable();
  MeshBuilder b;
  b.grid({1, 1, 1}, {10, 10, 0}, {11, 11, 1}, smoothField);
  const ImageRGBA image = render(spec, {b.volume()});
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 5; ++i) {
      EXPECT_FLOAT_EQ(image.at(i, j)[2], 0.3f);
      EXPECT_EQ(image.at(i, j)[3], 0.0f);
    }
}

TEST(ExactIntegrator, RefusesWhatItCannotIntegrate) {
  Spec spec = baseSpec(5, 4);
  spec.transfer_function = discontinuousTable();
  spec.transfer_function.color_model = "hsv";
  EXPECT_THROW(render(spec, {}), InputError);
  spec.transfer_function.color_model = "rgb";
  spec.lighting.model = "phong";
  EXPECT_THROW(render(spec, {}), InputError);
}


// ---- real data ----------------------------------------------------------------

class RealData : public testing::TestWithParam<std::string> {};

// The shipped example specs at a small size: no NaN/Inf, and the same bytes
// from a repeated run with another thread count.
TEST_P(RealData, RendersFiniteAndRepeatably) {
  const std::filesystem::path file = std::filesystem::path(VKVR_SOURCE_DIR) / "specs" / (GetParam() + ".json");
  Spec spec;
  std::vector<Volume> volumes;
  try {
    spec = loadSpec(file);
    volumes = loadVolumes(spec);
  } catch (const InputError& e) {
    GTEST_SKIP() << "data not available: " << e.what();
  }
  spec.image.width = 40;
  spec.image.height = 32;
  const ImageRGBA a = render(spec, volumes, 2), b = render(spec, volumes, 1);
  double alphaSum = 0;
  for (float v : a.rgba) ASSERT_TRUE(std::isfinite(v));
  for (size_t i = 3; i < a.rgba.size(); i += 4) alphaSum += a.rgba[i];
  EXPECT_GT(alphaSum, 0) << "the volume is not in view";
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
}

INSTANTIATE_TEST_SUITE_P(Specs, RealData, testing::Values("spx", "bluntfin", "loxpost", "ironprot_trilinear"),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace vkvr
