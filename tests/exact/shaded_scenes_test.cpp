// The exact integrator's lighting and objects (issue 20) against answers
// worked out here, independently of the integrator:
//  - a uniformly lit slab: s = z, so the normal is the same everywhere and a
//    directional light gives I = (g_shaded / tau)(1 - e^{-tau L}) + bg e^{-tau L},
//    g_shaded = g D + tau S (specs/README.md), D and S written out here; a
//    point light, whose factor varies along the ray, against composite
//    Simpson quadrature of the defining integral;
//  - flat-shaded tets: a lattice cell of a nonlinear field split into six
//    tets, each with its own gradient (solved here from its corners), each
//    ray clipped against every tet by barycentric coordinates, the
//    constant-factor pieces composited front to back;
//  - a sphere (VTK's vtkSphereSource triangles, tests/data/surface/sphere.json)
//    in a slab: nearest hit by a Moller-Trumbore test of every triangle,
//    the lit surface colour behind the volume in front of it;
//  - isosurfaces of s = z: semi-transparent (composited at the crossing)
//    and opaque (ending the ray, lit with the gradient's normal);
//  - the warnings and errors of loading objects (mesh/objects.h).
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "camera/camera.h"
#include "exact/exact_integrator.h"
#include "mesh/objects.h"
#include "mesh/regular_grid.h"
#include "spec/spec.h"
#include "util/error.h"

namespace vkvr {
namespace {

// The lattice g split into tets, field f at its points (grid 0 of the spec).
Volume tetVolume(const RegularGrid& g, const std::function<double(glm::dvec3)>& f) {
  Volume v;
  v.mesh = tetrahedralize(g);
  for (const glm::dvec3& p : v.mesh.points) v.scalar.push_back(f(p));
  v.location = FieldLocation::Vertex;
  v.topology = buildTopology(v.mesh);
  v.grid = 0;
  return v;
}

// The slab [-1, 1]^2 x [z0, z1] of n^3 cells split into tets, field f.
Volume slab(double z0, double z1, int n, const std::function<double(glm::dvec3)>& f) {
  RegularGrid g;
  g.dims = {n + 1, n + 1, n + 1};
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i <= n; ++i) {
      const double lo = a == 2 ? z0 : -1, hi = a == 2 ? z1 : 1;
      g.coords[size_t(a)].push_back(lo + (hi - lo) * i / n);
    }
  return tetVolume(g, f);
}

Spec sceneSpec(glm::dvec3 eye, double half = 0.9, int size = 8) {
  Spec s;
  s.view.eye = eye;
  s.view.look_at = {0, 0, 0};
  s.view.up = {0, 1, 0};
  s.view.left = s.view.bottom = -half;
  s.view.right = s.view.top = half;
  s.view.near = 0.5;
  s.view.far = 20;
  s.image.width = s.image.height = size;
  s.background.color = {0.1, 0.2, 0.3};
  s.dataset.grids.resize(1);
  return s;
}

const glm::dvec3 kColor{0.8, 0.5, 0.3};
const double kTau = 1.3;

void constantTable(Spec& s) { s.transfer_function.points = {{-10, kColor, kTau}, {10, kColor, kTau}}; }

LightingSpec lights(const std::string& model, std::vector<LightingSpec::Light> l, bool twoSided = true) {
  LightingSpec lighting;
  lighting.model = model;
  lighting.ambient = {0.2, 0.3, 0.4};
  lighting.material = {0.5, 0.7, 0.4, 10};
  lighting.lights = std::move(l);
  lighting.two_sided = twoSided;
  return lighting;
}

// D and S of specs/README.md at normal n (before the two-sided turn), light
// directions toward the lights Ls, toward the eye v.
struct Factors {
  glm::dvec3 d, s;
};
Factors factors(const LightingSpec& l, glm::dvec3 n, const std::vector<glm::dvec3>& towardLights,
                const std::vector<glm::dvec3>& colors, glm::dvec3 v) {
  if (l.two_sided && glm::dot(n, v) < 0) n = -n;
  Factors f{l.material.ambient * l.ambient, glm::dvec3(0.0)};
  for (size_t k = 0; k < towardLights.size(); ++k) {
    const glm::dvec3 L = towardLights[k];
    const double nl = glm::dot(n, L);
    if (nl <= 0) continue;
    f.d += l.material.diffuse * nl * colors[k];
    double sigma = 0;
    if (l.model == "phong") sigma = std::max(0.0, glm::dot(2 * nl * n - L, v));
    if (l.model == "blinn_phong") sigma = std::max(0.0, glm::dot(n, glm::normalize(L + v)));
    if (l.model != "lambert") f.s += l.material.specular * std::pow(sigma, l.material.specular_power) * colors[k];
  }
  return f;
}

glm::dvec3 glowOf(Glow glow) { return glow == Glow::WilliamsMax ? kColor * kTau : kColor; }

void expectPixel(const ImageRGBA& image, int i, int j, const glm::dvec3& rgb, double alpha, double tol = 2e-6) {
  const float* p = image.at(i, j);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], rgb[c], tol) << "pixel " << i << "," << j << " channel " << c;
  EXPECT_NEAR(p[3], alpha, tol) << "pixel " << i << "," << j << " alpha";
}

ImageRGBA render(const Spec& spec, const std::vector<Volume>& volumes, const SceneObjects& objects = {}) {
  ExactOptions o;
  o.threads = 2;
  return renderExact(spec, volumes, objects, o);
}

TEST(ShadedScenes, UniformlyLitSlabUnderADirectionalLight) {
  const glm::dvec3 dir(0.3, -0.2, -1), lightColor(1, 0.9, 0.8);
  const Volume v = slab(-0.5, 0.5, 2, [](glm::dvec3 p) { return p.z; });
  for (const char* model : {"lambert", "phong", "blinn_phong"})
    for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
      SCOPED_TRACE(std::string(model) + (glow == Glow::WilliamsMax ? " williams_max" : " wilhelms_van_gelder"));
      Spec spec = sceneSpec({0, 0, 5});
      constantTable(spec);
      spec.optical_model.glow = glow;
      spec.lighting = lights(model, {{"directional", dir, lightColor}});
      const ImageRGBA image = render(spec, {v});
      // grad s = z: n = (0, 0, -1), turned to the eye (0, 0, 1); L = -dir / |dir|; chord 1.
      const Factors f = factors(spec.lighting, {0, 0, -1}, {-glm::normalize(dir)}, {lightColor}, {0, 0, 1});
      const glm::dvec3 shaded = glowOf(glow) * f.d + kTau * f.s;
      const double t = std::exp(-kTau);
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) expectPixel(image, i, j, shaded / kTau * (1 - t) + spec.background.color * t, 1 - t);
    }
}

TEST(ShadedScenes, SlabUnderAPointLightMatchesQuadrature) {
  const glm::dvec3 light(0.4, -0.3, 1.5), lightColor(0.9, 1, 0.7);
  const Volume v = slab(-0.5, 0.5, 2, [](glm::dvec3 p) { return 2 * p.z; });
  for (const char* model : {"phong", "blinn_phong"})
    for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
      SCOPED_TRACE(model);
      Spec spec = sceneSpec({0, 0, 5});
      constantTable(spec);
      spec.optical_model.glow = glow;
      spec.lighting = lights(model, {{"point", light, lightColor}});
      const ImageRGBA image = render(spec, {v});
      const Camera camera(spec.view, spec.image);
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
          const glm::dvec2 c = camera.samplePosition(i, j);
          const Ray ray = camera.rayThrough(c.x, c.y);
          const double t0 = (0.5 - ray.origin.z) / ray.direction.z;
          // I = int_0^1 g_shaded(u) e^{-tau u} du + bg e^{-tau}, u the depth into the slab.
          auto integrand = [&](double u) {
            const glm::dvec3 p = ray.origin + (t0 + u) * ray.direction;
            const Factors f = factors(spec.lighting, {0, 0, -1}, {glm::normalize(light - p)}, {lightColor}, {0, 0, 1});
            return (glowOf(glow) * f.d + kTau * f.s) * std::exp(-kTau * u);
          };
          const int n = 4000;  // Simpson: error ~ h^4 f'''' (a smooth integrand: n.L > 0 throughout)
          glm::dvec3 sum = integrand(0) + integrand(1);
          for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * integrand(double(k) / n);
          const double t = std::exp(-kTau);
          expectPixel(image, i, j, sum / (3.0 * n) + spec.background.color * t, 1 - t);
        }
    }
}

// A lattice [-1, 1]^2 x [-0.5, 0.5] of n^3 cells under trilinear
// interpolation, field f at its samples.
Volume latticeSlab(int n, const std::function<double(glm::dvec3)>& f) {
  RegularGrid g;
  g.dims = {n + 1, n + 1, n + 1};
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i <= n; ++i) g.coords[size_t(a)].push_back(a == 2 ? -0.5 + double(i) / n : -1 + 2.0 * i / n);
  Volume v;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) v.scalar.push_back(f(g.point(i, j, k)));
  v.lattice = g;
  v.location = FieldLocation::Vertex;
  v.grid = 0;
  return v;
}

// A trilinear field (x y + z x + z / 2 is reproduced exactly by the
// trilinear interpolant, so its gradient (y + z, x, x + 1/2) is known here),
// lambert, one-sided (no turn: the factor is continuous, with kinks where
// n.L = 0), a directional and a point light, against Simpson quadrature.
TEST(ShadedScenes, TrilinearCellsLitByTheirAnalyticGradient) {
  auto field = [](glm::dvec3 p) { return p.x * p.y + p.z * p.x + 0.5 * p.z; };
  const Volume v = latticeSlab(3, field);
  const glm::dvec3 dir(0.3, -0.2, -1), light(0.4, -0.3, 1.5);
  for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
    Spec spec = sceneSpec({0.2, 0.1, 5});
    constantTable(spec);
    spec.optical_model.glow = glow;
    spec.lighting = lights("lambert", {{"directional", dir, glm::dvec3(1.0)}, {"point", light, {0.5, 0.6, 0.7}}}, false);
    spec.lighting.material = {0.5, 0.7, 1, 32};
    const ImageRGBA image = render(spec, {v});
    const Camera camera(spec.view, spec.image);
    const glm::dvec3 toEye = glm::normalize(spec.view.eye);
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        const glm::dvec2 c = camera.samplePosition(i, j);
        const Ray ray = camera.rayThrough(c.x, c.y);
        const double t0 = (0.5 - ray.origin.z) / ray.direction.z, t1 = (-0.5 - ray.origin.z) / ray.direction.z;
        const double len = t1 - t0;
        auto integrand = [&](double u) {
          const glm::dvec3 p = ray.origin + (t0 + u) * ray.direction;
          const glm::dvec3 grad(p.y + p.z, p.x, p.x + 0.5);
          const Factors f = factors(spec.lighting, -glm::normalize(grad), {-glm::normalize(dir), glm::normalize(light - p)},
                                    {glm::dvec3(1.0), {0.5, 0.6, 0.7}}, toEye);
          return glowOf(glow) * f.d * std::exp(-kTau * u);
        };
        const int n = 20000;  // Simpson; the kinks cost O(h^2)
        glm::dvec3 sum = integrand(0) + integrand(len);
        for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * integrand(len * k / n);
        const double t = std::exp(-kTau * len);
        expectPixel(image, i, j, sum * len / (3.0 * n) + spec.background.color * t, 1 - t);
      }
  }
}

// One cube [-0.5, 0.5]^3 of a nonlinear field, split into six tets.
TEST(ShadedScenes, FlatShadedTetsAreLitByTheirOwnGradients) {
  auto field = [](glm::dvec3 p) { return p.x * p.y + 0.7 * p.z * p.z + 0.4 * p.x - 0.2 * p.y * p.z; };
  RegularGrid g;
  g.dims = {2, 2, 2};
  for (auto& c : g.coords) c = {-0.5, 0.5};
  const Volume v = tetVolume(g, field);
  ASSERT_EQ(v.mesh.tets.size(), 6u);
  const glm::dvec3 dir(-0.4, -0.5, -1), head(0.5, 0.5, 0.5);
  for (const auto& [model, twoSided] : {std::pair{"phong", true}, std::pair{"blinn_phong", false}})
    for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
      SCOPED_TRACE(model);
      Spec spec = sceneSpec({0.7, 0.4, 5}, 0.8, 12);
      constantTable(spec);
      spec.optical_model.glow = glow;
      spec.lighting = lights(model, {{"directional", dir, glm::dvec3(1.0)}, {"headlight", {}, head}}, twoSided);
      spec.lighting.ambient = {0.1, 0.1, 0.1};
      const ImageRGBA image = render(spec, {v});
      const Camera camera(spec.view, spec.image);
      const glm::dvec3 toEye = glm::normalize(spec.view.eye - spec.view.look_at);
      int lit = 0;
      for (int j = 0; j < 12; ++j)
        for (int i = 0; i < 12; ++i) {
          const glm::dvec2 c = camera.samplePosition(i, j);
          const Ray ray = camera.rayThrough(c.x, c.y);
          struct Seg {
            double t0, t1;
            glm::dvec3 shaded;
          };
          std::vector<Seg> segs;
          for (const auto& tet : v.mesh.tets) {
            glm::dvec3 p[4];
            double s[4];
            for (int k = 0; k < 4; ++k) p[k] = v.mesh.points[size_t(tet[size_t(k)])], s[k] = v.scalar[size_t(tet[size_t(k)])];
            // Barycentric coordinates along the ray: lambda(t) = M^-1 (o + t d - p0).
            const glm::dmat3 inv = glm::inverse(glm::dmat3(p[1] - p[0], p[2] - p[0], p[3] - p[0]));
            const glm::dvec3 a = inv * (ray.origin - p[0]), b = inv * ray.direction;
            double lo = -INFINITY, hi = INFINITY;
            auto clip = [&](double a0, double b0) {  // a0 + t b0 >= 0
              if (b0 > 0) lo = std::max(lo, -a0 / b0);
              else if (b0 < 0) hi = std::min(hi, -a0 / b0);
              else if (a0 < 0) hi = -INFINITY;
            };
            for (int k = 0; k < 3; ++k) clip(a[k], b[k]);
            clip(1 - a.x - a.y - a.z, -(b.x + b.y + b.z));
            if (!(hi > lo)) continue;
            // The gradient: grad . (p_k - p_0) = s_k - s_0.
            const glm::dvec3 grad = glm::transpose(inv) * glm::dvec3(s[1] - s[0], s[2] - s[0], s[3] - s[0]);
            const Factors f = factors(spec.lighting, -grad / glm::length(grad), {-glm::normalize(dir), toEye},
                                      {glm::dvec3(1.0), head}, toEye);
            segs.push_back({lo, hi, glowOf(glow) * f.d + kTau * f.s});
          }
          std::sort(segs.begin(), segs.end(), [](const Seg& x, const Seg& y) { return x.t0 < y.t0; });
          glm::dvec3 rgb = spec.background.color;
          double transmittance = 1;
          for (auto it = segs.rbegin(); it != segs.rend(); ++it) {
            const double t = std::exp(-kTau * (it->t1 - it->t0));
            rgb = it->shaded / kTau * (1 - t) + t * rgb;
            transmittance *= t;
          }
          lit += segs.size() > 1;
          expectPixel(image, i, j, rgb, 1 - transmittance);
        }
      EXPECT_GT(lit, 20);  // most rays cross several tets, of different normals
    }
}

TriangleMesh vtkSphere(double radius, glm::dvec3 centre) {
  std::ifstream in(std::string(VKVR_TEST_DATA) + "/surface/sphere.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  TriangleMesh m;
  for (const auto& p : j["points"]) m.points.push_back(centre + radius * glm::dvec3(p[0], p[1], p[2]));
  for (const auto& t : j["triangles"]) m.triangles.push_back({int32_t(t[0]), int32_t(t[1]), int32_t(t[2])});
  return m;
}

TEST(ShadedScenes, SphereInASlabHidesWhatIsBehindIt) {
  const Volume v = slab(-0.5, 0.5, 2, [](glm::dvec3 p) { return p.z; });
  const glm::dvec3 centre(0.05, -0.03, 0.0), sphereColor(0.2, 0.9, 0.6);
  const double radius = 0.45;
  Spec spec = sceneSpec({0.013, 0.021, 5}, 0.6, 16);
  constantTable(spec);
  spec.lighting = lights("lambert", {{"headlight", {}, glm::dvec3(1.0)}});
  spec.dataset.grids[0].shaded = false;  // the volume is unshaded; the sphere is lit
  SceneObjects objects;
  OpaqueSurface s;
  s.mesh = vtkSphere(radius, centre);
  s.color = sphereColor;
  s.shaded = true;
  objects.surfaces.push_back(s);
  const ImageRGBA image = render(spec, {v}, objects);
  const Camera camera(spec.view, spec.image);
  const glm::dvec3 toEye = glm::normalize(spec.view.eye);
  int hits = 0;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      const glm::dvec2 c = camera.samplePosition(i, j);
      const Ray ray = camera.rayThrough(c.x, c.y);
      const double tIn = (0.5 - ray.origin.z) / ray.direction.z, tOut = (-0.5 - ray.origin.z) / ray.direction.z;
      double tHit = INFINITY;
      glm::dvec3 normal(0.0);
      for (const auto& t : s.mesh.triangles) {  // Moller-Trumbore
        const glm::dvec3 a = s.mesh.points[size_t(t[0])], e1 = s.mesh.points[size_t(t[1])] - a,
                         e2 = s.mesh.points[size_t(t[2])] - a;
        const glm::dvec3 pv = glm::cross(ray.direction, e2);
        const double det = glm::dot(e1, pv);
        if (std::fabs(det) < 1e-14) continue;
        const glm::dvec3 tv = ray.origin - a;
        const double u = glm::dot(tv, pv) / det;
        const glm::dvec3 qv = glm::cross(tv, e1);
        const double w = glm::dot(ray.direction, qv) / det, th = glm::dot(e2, qv) / det;
        if (u < 0 || w < 0 || u + w > 1 || th >= tHit) continue;
        tHit = th;
        normal = glm::normalize(glm::cross(e1, e2));
      }
      glm::dvec3 behind = spec.background.color;
      double tEnd = tOut, alphaBehind = 0;
      if (tHit < INFINITY) {
        ++hits;
        const Factors f = factors(spec.lighting, normal, {toEye}, {glm::dvec3(1.0)}, toEye);
        behind = sphereColor * f.d;
        tEnd = tHit;
        alphaBehind = 1;
      }
      const double t = std::exp(-kTau * (tEnd - tIn));
      expectPixel(image, i, j, kColor * (1 - t) + t * behind, 1 - t * (1 - alphaBehind));
    }
  EXPECT_GT(hits, 50);
  EXPECT_LT(hits, 256);
}

TEST(ShadedScenes, IsosurfacesOfASlab) {
  const Volume v = slab(-0.5, 0.5, 3, [](glm::dvec3 p) { return p.z; });
  const glm::dvec3 isoColor(0.9, 0.2, 0.4);
  const double value = 0.1;
  const double front = std::exp(-kTau * (0.5 - value)), back = std::exp(-kTau * (value + 0.5));
  {  // semi-transparent, unlit: composited at z = value
    Spec spec = sceneSpec({0, 0, 5});
    constantTable(spec);
    SceneObjects objects;
    objects.isosurfaces.push_back({0, {v}, value, 0.4, isoColor, false, false});
    const ImageRGBA image = render(spec, {v}, objects);
    const glm::dvec3 behind = kColor * (1 - back) + back * spec.background.color;
    const glm::dvec3 want = kColor * (1 - front) + front * (0.4 * isoColor + 0.6 * behind);
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) expectPixel(image, i, j, want, 1 - front * 0.6 * back);
  }
  {  // opaque and lit with the gradient's normal, the volume unshaded
    Spec spec = sceneSpec({0, 0, 5});
    constantTable(spec);
    spec.lighting = lights("phong", {{"directional", {0.2, 0.1, -1}, glm::dvec3(1.0)}});
    spec.dataset.grids[0].shaded = false;
    SceneObjects objects;
    objects.isosurfaces.push_back({0, {v}, value, 1.0, isoColor, true, false});
    const ImageRGBA image = render(spec, {v}, objects);
    const Factors f = factors(spec.lighting, {0, 0, -1}, {-glm::normalize(glm::dvec3(0.2, 0.1, -1))},
                              {glm::dvec3(1.0)}, {0, 0, 1});
    const glm::dvec3 want = kColor * (1 - front) + front * (isoColor * f.d + f.s);
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) expectPixel(image, i, j, want, 1.0);
  }
}

// ---- loading objects: warnings and errors ---------------------------------

Spec fileSpec() {
  Spec spec = sceneSpec({0, 0, 5});
  constantTable(spec);
  spec.source = "scene.json";
  return spec;
}

ObjectSpec sphereObject(const std::string& file, const std::string& format) {
  ObjectSpec o;
  o.type = "opaque_mesh";
  o.path = std::string(VKVR_TEST_DATA) + "/surface/" + file;
  o.format = format;
  return o;
}

TEST(ShadedScenes, VertexNormalsFromAFileWithoutThemAreRefused) {
  Spec spec = fileSpec();
  spec.objects = {sphereObject("sphere.off", "off")};
  spec.objects[0].normals = "vertex";
  const Volume v = slab(-0.5, 0.5, 1, [](glm::dvec3 p) { return p.z; });
  try {
    loadObjects(spec, {v});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene.json"), std::string::npos) << what;
    EXPECT_NE(what.find("/objects/0/normals"), std::string::npos) << what;
    EXPECT_NE(what.find("sphere.off"), std::string::npos) << what;
  }
  spec.objects = {sphereObject("sphere_normals.off", "off")};
  spec.objects[0].normals = "vertex";
  const SceneObjects o = loadObjects(spec, {v});
  ASSERT_EQ(o.surfaces.size(), 1u);
  EXPECT_TRUE(o.surfaces[0].vertexNormals);
  EXPECT_EQ(o.surfaces[0].mesh.cornerNormals.size(), o.surfaces[0].mesh.triangles.size());
}

TEST(ShadedScenes, AMeshThatMissesTheVolumeIsWarnedAbout) {
  Spec spec = fileSpec();
  const Volume v = slab(-0.5, 0.5, 1, [](glm::dvec3 p) { return p.z; });
  spec.objects = {sphereObject("sphere.off", "off")};
  spec.objects[0].transform = glm::scale(glm::translate(glm::dmat4(1.0), {0, 0, 0}), glm::dvec3(0.2));
  EXPECT_TRUE(loadObjects(spec, {v}).warnings.empty());  // inside the slab
  spec.objects[0].transform = glm::translate(glm::dmat4(1.0), {40, 0, 0});
  const SceneObjects out = loadObjects(spec, {v});
  ASSERT_EQ(out.warnings.size(), 1u);
  EXPECT_NE(out.warnings[0].find("/objects/0"), std::string::npos) << out.warnings[0];
  EXPECT_NE(out.warnings[0].find("outside the view"), std::string::npos) << out.warnings[0];
}

// tests/data/mesh/grid.vtk (field s, 0 .. 11) with the isosurface s = value of it.
Spec gridIsosurfaceSpec(double value, double opacity) {
  Spec spec = fileSpec();
  GridSpec g;
  g.format = "vtk";
  g.path = std::string(VKVR_TEST_DATA) + "/mesh/grid.vtk";
  g.field = "s";
  spec.dataset.grids = {g};
  ObjectSpec iso;
  iso.type = "isosurface";
  iso.grid = 0;
  iso.field = "s";
  iso.value = value;
  iso.opacity = opacity;
  spec.objects = {iso};
  return spec;
}

TEST(ShadedScenes, AnIsovalueOutsideTheRangeIsWarnedAboutAndEmpty) {
  Spec spec = gridIsosurfaceSpec(12.5, 0.5);
  const std::vector<Volume> volumes = loadVolumes(spec);
  const SceneObjects out = loadObjects(spec, volumes);
  ASSERT_EQ(out.warnings.size(), 1u);
  EXPECT_NE(out.warnings[0].find("12.5"), std::string::npos) << out.warnings[0];
  EXPECT_NE(out.warnings[0].find("[0, 11]"), std::string::npos) << out.warnings[0];
  ASSERT_EQ(out.isosurfaces.size(), 1u);
  EXPECT_TRUE(out.isosurfaces[0].empty);
  // The image is the volume's alone.
  ExactOptions o;
  o.threads = 1;
  EXPECT_EQ(renderExact(spec, volumes, out, o).rgba, renderExact(spec, volumes, SceneObjects{}, o).rgba);
  spec.objects[0].value = 5.5;  // inside: no warning, a surface that shows
  const SceneObjects inside = loadObjects(spec, volumes);
  EXPECT_TRUE(inside.warnings.empty());
  EXPECT_FALSE(inside.isosurfaces[0].empty);
}

// An isosurface of the rendered field takes the loaded volumes of its grid:
// the file is not read a second time (so a path gone since does not matter),
// while volumes that came from no spec grid (built in code) send it to the file.
TEST(ShadedScenes, AnIsosurfaceOfTheRenderedFieldTakesTheLoadedVolumes) {
  Spec spec = gridIsosurfaceSpec(5.5, 1.0);
  std::vector<Volume> volumes = loadVolumes(spec);
  spec.dataset.grids[0].path = std::string(VKVR_TEST_DATA) + "/mesh/no_such_grid.vtk";
  const SceneObjects out = loadObjects(spec, volumes);
  ASSERT_EQ(out.isosurfaces.size(), 1u);
  ASSERT_EQ(out.isosurfaces[0].volumes.size(), volumes.size());
  EXPECT_EQ(out.isosurfaces[0].volumes[0].scalar, volumes[0].scalar);
  EXPECT_EQ(out.isosurfaces[0].volumes[0].mesh.tets, volumes[0].mesh.tets);
  for (Volume& v : volumes) v.grid = -1;
  EXPECT_THROW(loadObjects(spec, volumes), InputError);
}

}  // namespace
}  // namespace vkvr
