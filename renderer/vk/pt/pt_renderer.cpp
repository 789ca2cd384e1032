#include "vk/pt/pt_renderer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <future>
#include <optional>
#include <span>
#include <tuple>

#include <nlohmann/json.hpp>

#include "camera/camera.h"
#include "mesh/objects.h"
#include "optics/optics.h"
#include "optics/preintegration_table.h"
#include "optics/shading.h"
#include "spirv.h"
#include "transfer/transfer_function.h"
#include "util/error.h"
#include "util/parallel.h"
#include "vk/context.h"
#include "vk/framebuffer.h"
#include "vk/lighting_texels.h"
#include "vk/object_pass.h"
#include "vk/pipeline_cache.h"
#include "vk/pt/visibility_sort.h"

namespace vkvr::pt {
using gpu::Buffer;
using gpu::Context;
using gpu::PipelineCache;
using gpu::ensureSize;
using gpu::shaderModule;

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Layouts shared with shaders/pt_common.glsl (std430).
// pt_common.glsl's Tet: corners relative to the eye with their scalars in w,
// and what pt.frag intersects a pixel's ray with (Tet.ray).
struct GpuTet {
  glm::vec4 p[4];
  glm::vec4 ray[5];
};
struct GpuVertex {
  glm::vec4 pos, front, back, misc;
};
struct GpuTetLines {
  glm::vec4 belowValue, belowSlope, aboveValue, aboveSlope;
};
struct PushConstants {
  glm::vec4 u, v, w, window, viewport, depthRange;
  glm::uvec4 counts;
};
struct SpecConstants {
  int32_t integration, tfPre, interpScreen, opacityLinear, model, glow, psiSize, quantize;
  float tauMax;
  int32_t perspective, tfEntries;
  int32_t shaded;  // no shader constant: picks the VKVR_SHADED modules (and keys their pipelines)
  int32_t objectsDepthTest, crossedIsosurfaces;  // pt_objects.glsl's, only in the VKVR_OBJECTS modules
  int32_t objects;  // no shader constant: picks the VKVR_OBJECTS modules (and keys their pipelines)
};
constexpr uint32_t kSpecConstants = 12, kObjectSpecConstants = 14;
struct DrawCommand {  // VkDrawIndexedIndirectCommand
  uint32_t indexCount, instanceCount, firstIndex;
  int32_t vertexOffset;
  uint32_t firstInstance;
};

constexpr uint32_t kSlotsPerTet = 5;  // thick vertex + hull ring (tet_project.comp)
// Where the fragments interpolate values from the vertices (interp=screen,
// gouraud: tet_project.comp's kInterpolated), the Shirley-Tuchman triangles
// fanned from the thick vertex; where every fragment finds its own segment,
// the hull alone, as one or two triangles: the same fragments from half the
// triangles (lavapipe's cost per triangle is most of a frame).
constexpr uint32_t kFanIndices[12] = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1};
constexpr uint32_t kHullIndices[6] = {1, 2, 3, 1, 3, 4};
bool interpolatesVertices(const Approximations& a) {
  return a.interp == Interpolation::Screen || a.integration == Integration::Gouraud;
}
constexpr uint32_t kChunkTets = 1u << 17;  // vertex buffer of 40 MiB per chunk

// All volumes of the spec as one mesh: points, tets, corner scalars, topology.
struct MergedMesh {
  std::vector<glm::dvec3> points;
  std::vector<std::array<int32_t, 4>> tets;
  std::vector<glm::vec4> cornerScalars;
  TetTopology topology;
};

MergedMesh merge(const std::vector<Volume>& volumes) {
  MergedMesh m;
  size_t points = 0, tets = 0;
  for (const Volume& vol : volumes) points += vol.mesh.points.size(), tets += vol.mesh.tets.size();
  m.points.reserve(points);
  m.tets.reserve(tets);
  m.cornerScalars.reserve(tets);
  m.topology.neighbor.reserve(tets);
  for (const Volume& vol : volumes) {
    const int32_t pointBase = int32_t(m.points.size()), tetBase = int32_t(m.tets.size());
    m.points.insert(m.points.end(), vol.mesh.points.begin(), vol.mesh.points.end());
    for (size_t t = 0; t < vol.mesh.tets.size(); ++t) {
      const auto& v = vol.mesh.tets[t];
      m.tets.push_back({v[0] + pointBase, v[1] + pointBase, v[2] + pointBase, v[3] + pointBase});
      glm::vec4 s;
      for (int k = 0; k < 4; ++k)
        s[k] = float(vol.location == FieldLocation::Cell ? vol.scalar[t] : vol.scalar[size_t(v[k])]);
      m.cornerScalars.push_back(s);
      std::array<int32_t, 4> nb = vol.topology.neighbor.empty() ? std::array<int32_t, 4>{-1, -1, -1, -1}
                                                                 : vol.topology.neighbor[t];
      for (auto& n : nb)
        if (n >= 0) n += tetBase;
      m.topology.neighbor.push_back(nb);
    }
  }
  return m;
}

// Whether the spec's lighting shades any volume (as the CPU integrator decides).
bool isShaded(const Spec& spec, const std::vector<Volume>& volumes) {
  return std::any_of(volumes.begin(), volumes.end(), [&](const Volume& vol) { return gridShaded(spec, vol.grid); });
}

// Per tet of the merged mesh (merge's order) its unit normal -grad s/|grad s|
// with w = 1, from the linear interpolant's constant gradient in double (the
// CPU integrator's tetGradients and gradientNormal), or 0 where it is unshaded:
// an unlit grid, a scalar per cell (no gradient within a tet) or
// |grad s| <= gradient_floor.
std::vector<glm::vec4> tetNormals(const Spec& spec, const std::vector<Volume>& volumes) {
  std::vector<glm::vec4> normals;
  for (const Volume& vol : volumes) {
    const bool lit = gridShaded(spec, vol.grid) && vol.location == FieldLocation::Vertex;
    if (!lit) {
      normals.resize(normals.size() + vol.mesh.tets.size(), glm::vec4(0.0f));
      continue;
    }
    for (const glm::dvec3& g : tetGradients(vol.mesh, vol.scalar)) {
      const std::optional<glm::dvec3> n = gradientNormal(g, spec.lighting.gradient_floor);
      normals.push_back(n ? glm::vec4(glm::vec3(*n), 1.0f) : glm::vec4(0.0f));
    }
  }
  return normals;
}

void checkSupported(const Spec& spec, const Approximations& a, size_t maxPoints) {
  const std::string src = spec.source.string();
  if (spec.transfer_function.points.empty())
    throw InputError(src, "/transfer_function/points", "the projected-tetrahedra renderer needs at least one point");
  if (spec.transfer_function.points.size() > maxPoints)
    throw InputError(src, "/transfer_function/points",
                     "the projected-tetrahedra renderer takes at most " + std::to_string(maxPoints) +
                         " points on this device (the size of its uniform buffers); got " +
                         std::to_string(spec.transfer_function.points.size()) + "; use method exact");
  if (a.integration == Integration::PreIntegrated && a.tf == TransferOrder::Pre)
    throw InputError(src, "/renderer/approximations/tf",
                     "preint:N indexes its table by the scalar and needs tf=post; with tf=pre use integration=exact, "
                     "psi:N, average or gouraud");
  if (a.integration == Integration::PreIntegrated && a.quantizeVertexColors)
    throw InputError(src, "/renderer/approximations/integration",
                     "preint:N tabulates float colours and cannot reproduce preset=vtk's 8-bit vertex colours; "
                     "drop preset=vtk or use integration=exact, psi:N, average or gouraud");
  if (a.integration == Integration::PreIntegrated && a.opacity == OpacityModel::Linear)
    throw InputError(src, "/renderer/approximations/opacity",
                     "preint:N tabulates the exp opacity model; use opacity=exp with preint:N");
  if (a.integration == Integration::Psi &&
      !(spec.optical_model.model == OpticalModel::AbsorptionEmission && spec.optical_model.glow == Glow::WilliamsMax))
    throw InputError(src, "/renderer/approximations/integration",
                     "psi:N applies to absorption_emission with glow williams_max");
  if (spec.lighting.model != "none") {
    // Objects are lit at their points (per fragment, per crossing), point
    // lights included; only a shaded volume's segments see the direction vary.
    bool volumeShaded = false;
    for (size_t n = 0; n < spec.dataset.grids.size(); ++n) volumeShaded = volumeShaded || gridShaded(spec, int(n));
    for (size_t i = 0; i < spec.lighting.lights.size(); ++i)
      if (spec.lighting.lights[i].type == "point" && a.pointLight == PointLight::Exact && volumeShaded)
        throw InputError(src, "/lighting/lights/" + std::to_string(i) + "/type",
                         "method pt shades a volume exactly with directional lights and headlights only: a point "
                         "light's direction varies along each segment; use method exact, a directional light, "
                         "\"shaded\": false on the grids (objects are lit by point lights exactly), or the "
                         "approximation point_light=centroid");
    if ((a.integration == Integration::PreIntegrated || a.integration == Integration::Gouraud) &&
        spec.optical_model.model != OpticalModel::AbsorptionEmission)
      throw InputError(src, "/renderer/approximations/integration",
                       "preint:N and gouraud shade a segment's integrated light (D E + S (1 - T)), which holds under "
                       "absorption_emission only; use integration=exact, psi:N or average");
  }
  if (spec.image.samples_per_pixel != 1)
    throw InputError(src, "/image/samples_per_pixel", "method pt renders one sample per pixel");
  for (size_t n = 0; n < spec.dataset.grids.size(); ++n)
    if (spec.dataset.grids[n].interpolation != "linear")
      throw InputError(src, "/dataset/grids/" + std::to_string(n) + "/interpolation",
                       "method pt projects linear tetrahedra; a \"" + spec.dataset.grids[n].interpolation +
                           "\" grid needs method exact (or interpolation \"linear\", its conforming tet split)");
}

// The planes of a tet's faces (face k opposite corner k), each oriented so
// that it is positive inside the tet. A face's plane is the same numbers in
// every tet that shares it, only negated: it is computed from the face's
// corners in lexicographic order of their positions (so also where two grids
// meet, each with its own copy of the points) and scaled so that its normal's
// first nonzero component is positive, before the orientation. Negation
// commutes with float rounding, so the ray depth where two neighbours cross
// their face is bit-identical in both, and a ray lying in the face is inside
// exactly one of them (pt.frag's tie rule): no gap and no double count,
// whatever the view.
std::array<glm::dvec4, 4> orientedFacePlanes(const glm::dvec3 p[4]) {
  std::array<glm::dvec4, 4> planes;
  for (int k = 0; k < 4; ++k) {
    std::array<int, 3> f{};
    for (int i = 0, m = 0; i < 4; ++i)
      if (i != k) f[size_t(m++)] = i;
    std::sort(f.begin(), f.end(), [p](int a, int b) {
      return std::tie(p[a].x, p[a].y, p[a].z) < std::tie(p[b].x, p[b].y, p[b].z);
    });
    glm::dvec3 n = glm::cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]]);
    const double first = n.x != 0.0 ? n.x : n.y != 0.0 ? n.y : n.z;
    if (first < 0.0) n = -n;
    const glm::dvec4 plane(n, -glm::dot(n, p[f[0]]));
    planes[size_t(k)] = glm::dot(glm::dvec3(plane), p[k]) + plane.w >= 0.0 ? plane : -plane;
  }
  return planes;
}

// The ray through framebuffer point (px, py) (gl_FragCoord), relative to the
// eye, with x = x0 + dx px and y = y0 + dy py on the view plane: seen
// orthographically, origin x u + y v and direction -w, its parameter t the
// depth; in perspective, origin the eye and direction D = -f w + x u + y v
// (f the view plane distance; not normalised), its parameter the depth over f.
struct PixelRays {
  glm::dvec3 u, v, w;
  double x0, dx, y0, dy;
};

// What pt.frag's orthographic reconstruction evaluates (pt_common.glsl's
// kOrthographicRays): rays are parallel, so the depth where the ray through
// (px, py) crosses face plane k, t_k = -P_k(origin) / beta_k, and the scalar at
// depth t on it are affine in (px, py) (and t). ray[0..2]: t_k = ray[0][k] px +
// ray[1][k] py + ray[2][k]; ray[3][k] = 1 where the ray enters the tet through
// face k, 0 where it leaves; ray[4]: s = dot(ray[4].xyz, (px, py, 1)) +
// ray[4].w t (from the barycentric planes). A face parallel to the rays (to
// 1e-12 radians, decided on the shared plane, so alike in both neighbours)
// has ray[3][k] = 2 and ray[0..2] its oriented plane's value P_k(origin)
// instead: the ray is inside where that is positive.
void orthographicRayTet(const std::array<glm::dvec4, 4>& faces, const std::array<glm::dvec4, 4>& barycentric,
                        const glm::vec4& s, const PixelRays& r, glm::vec4 out[5]) {
  glm::dvec4 scalar(0.0);
  for (int k = 0; k < 4; ++k) {
    const auto affine = [&r](const glm::dvec4& plane) {  // plane(origin) = a px + b py + c; beta = d plane / dt
      const glm::dvec3 n(plane);
      const double nu = glm::dot(n, r.u), nv = glm::dot(n, r.v);
      return glm::dvec4(nu * r.dx, nv * r.dy, nu * r.x0 + nv * r.y0 + plane.w, -glm::dot(n, r.w));
    };
    const glm::dvec4 f = affine(faces[size_t(k)]);
    if (std::abs(f.w) <= 1e-12 * glm::length(glm::dvec3(faces[size_t(k)]))) {
      for (int i = 0; i < 3; ++i) out[i][k] = float(f[i]);
      out[3][k] = 2.0f;
    } else {
      for (int i = 0; i < 3; ++i) out[i][k] = float(-f[i] / f.w);
      out[3][k] = f.w > 0.0 ? 1.0f : 0.0f;
    }
    scalar += double(s[k]) * affine(barycentric[size_t(k)]);
  }
  out[4] = glm::vec4(scalar);
}

// What pt.frag's perspective reconstruction evaluates (pt_common.glsl's
// kPerspectiveRays): the ray's direction D is affine in (px, py), so along
// t D face plane k reads P_k(t D) = w_k + t n_k.D with n_k.D = ray[0][k] px +
// ray[1][k] py + ray[2][k], and ray[3][k] = w_k (the plane's value at the
// eye): the crossing is t_k = -w_k / n_k.D, entering where n_k.D > 0. The
// scalar is s(t D) = ray[4].w + t (dot(ray[4].xyz, (px, py, 1))), from the
// barycentric planes. Coefficients of a plane negated are the same numbers
// negated, so neighbours cross their face bit-identically.
void perspectiveRayTet(const std::array<glm::dvec4, 4>& faces, const std::array<glm::dvec4, 4>& barycentric,
                       const glm::vec4& s, const PixelRays& r, double f, glm::vec4 out[5]) {
  const auto affine = [&r, f](const glm::dvec4& plane) {  // n.D = a px + b py + c, and the plane at the eye
    const glm::dvec3 n(plane);
    const double nu = glm::dot(n, r.u), nv = glm::dot(n, r.v);
    return glm::dvec4(nu * r.dx, nv * r.dy, nu * r.x0 + nv * r.y0 - f * glm::dot(n, r.w), plane.w);
  };
  glm::dvec4 scalar(0.0);
  for (int k = 0; k < 4; ++k) {
    const glm::dvec4 a = affine(faces[size_t(k)]);
    for (int i = 0; i < 4; ++i) out[i][k] = float(a[i]);
    scalar += double(s[k]) * affine(barycentric[size_t(k)]);
  }
  out[4] = glm::vec4(scalar);
}

vk::Format formatOf(FramebufferFormat f) {
  switch (f) {
    case FramebufferFormat::Rgba32f: return vk::Format::eR32G32B32A32Sfloat;
    case FramebufferFormat::Rgba16f: return vk::Format::eR16G16B16A16Sfloat;
    case FramebufferFormat::Rgba8: return vk::Format::eR8G8B8A8Unorm;
  }
  return vk::Format::eR32G32B32A32Sfloat;
}
std::vector<float> psiTable(int n) {
  std::vector<float> t(size_t(n) * size_t(n), 0.0f);
  auto depth = [n](int i) { const double g = double(i) / (n - 1); return g / (1.0 - g); };
  for (int r = 0; r < n - 1; ++r)  // the last row and column (infinite depth) stay 0
    for (int c = 0; c < n - 1; ++c) t[size_t(r) * n + c] = float(psi(depth(r), depth(c)));
  return t;
}

// preint:N: the table spans the mesh's scalars and lengths up to its longest
// tet edge (a tet's diameter: no segment through it is longer).
std::vector<float> preintegrated(const Spec& spec, const MergedMesh& mesh, int n) {
  float sMin = 0, sMax = 0;
  double lengthMax = 0;
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const glm::vec4 s = mesh.cornerScalars[t];
    const float lo = std::min(std::min(s.x, s.y), std::min(s.z, s.w)), hi = std::max(std::max(s.x, s.y), std::max(s.z, s.w));
    sMin = t ? std::min(sMin, lo) : lo;
    sMax = t ? std::max(sMax, hi) : hi;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        lengthMax = std::max(lengthMax, glm::distance(mesh.points[size_t(mesh.tets[t][i])], mesh.points[size_t(mesh.tets[t][j])]));
  }
  return buildPreintegrationTable(TransferFunction(spec.transfer_function), spec.optical_model.model,
                                  spec.optical_model.glow, sMin, sMax, lengthMax, n)
      .packed();
}

// Which settings have a simple-tet pipeline (pt_common.glsl's kSimpleTets):
// those whose fragments integrate exactly, by Psi or by the average from the
// table at the front and back.
bool hasSimplePipeline(const Approximations& a) {
  return !a.quantizeVertexColors && (a.integration == Integration::Exact || a.integration == Integration::Psi ||
                                     a.integration == Integration::Average);
}

// Whether a tet may be drawn by the simple-tet pipeline: what kSimpleTets
// promises, decided conservatively (the shaders work in float).
constexpr int kMaxParts = 4;  // pt_common.glsl's: its fragments cut a segment into at most this many parts
class SimpleTetTest {
 public:
  SimpleTetTest(const Spec& spec, const Approximations& a)
      : tfPre_(a.tf == TransferOrder::Pre),
        thin_(spec.optical_model.model == OpticalModel::AbsorptionEmission && a.integration != Integration::Psi),
        // optics.glsl's kSmallDepth per part, with a margin for float lengths.
        thinDepth_(1.0 - 1e-3),
        near_(spec.view.near) {
    for (const auto& pt : spec.transfer_function.points) {
      s_.push_back(float(pt.s));
      tau_.push_back(pt.extinction);
    }
  }
  // p: corners relative to the eye; z: their depths; s: corner scalars (as the GPU has them).
  bool operator()(const glm::dvec3 p[4], const double z[4], const glm::vec4& s) const {
    for (int k = 0; k < 4; ++k)
      if (!(z[k] > near_ + 1e-5 * std::max(1.0, std::abs(near_)))) return false;  // near the near plane
    const float lo = std::min(std::min(s.x, s.y), std::min(s.z, s.w)), hi = std::max(std::max(s.x, s.y), std::max(s.z, s.w));
    int breakpoints = 0;  // distinct table points within [lo, hi], as tet_project.comp counts them
    for (size_t i = 0; i < s_.size(); ++i)
      if (s_[i] >= lo && s_[i] <= hi && (breakpoints == 0 || s_[i] != s_[i - 1])) ++breakpoints;
    if (!tfPre_ && breakpoints > 1) return false;
    if (!thin_) return true;
    double diameter = 0;  // no segment through the tet is longer than its longest edge
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) diameter = std::max(diameter, glm::distance(p[i], p[j]));
    // tau along a segment is piecewise linear in the scalar (tf=post) or
    // linear between corner values (tf=pre): its largest value is at a corner
    // scalar or at a table point between them.
    double tauMax = 0;
    for (int k = 0; k < 4; ++k) tauMax = std::max(tauMax, tauAt(s[k]));
    if (!tfPre_)
      for (size_t i = 0; i < s_.size(); ++i)
        if (s_[i] >= lo && s_[i] <= hi) tauMax = std::max(tauMax, tau_[i]);
    return diameter * tauMax <= kMaxParts * thinDepth_;
  }

 private:
  double tauAt(float s) const {  // the table's tau at s (both sides of a discontinuity: the larger)
    if (s <= s_.front()) return tau_.front();
    if (s >= s_.back()) return tau_.back();
    size_t k = 0;
    while (s_[k + 1] < s) ++k;
    if (s_[k + 1] == s) return std::max(tau_[k + 1], k + 2 < s_.size() && s_[k + 2] == s ? tau_[k + 2] : 0.0);
    return tau_[k] + (tau_[k + 1] - tau_[k]) * (double(s) - s_[k]) / (double(s_[k + 1]) - s_[k]);
  }
  bool tfPre_, thin_;
  double thinDepth_, near_;
  std::vector<float> s_;
  std::vector<double> tau_;
};

// The isovalues pt.frag crosses (pt_objects.glsl; vk/object_pass.h's
// crossedInVolume), and whether one may cross a tet: lie within its corner
// scalars, widened for the float rounding of the fragments' interpolated
// scalars. Such tets are the general pipeline's, so that the simple-tet
// shader holds no crossing code (on lavapipe every fragment would run it).
class IsosurfaceCrossings {
 public:
  IsosurfaceCrossings(const SceneObjects& objects, const std::vector<Volume>& volumes) {
    for (const IsosurfaceField& f : objects.isosurfaces)
      if (gpu::crossedInVolume(f, volumes)) values_.push_back(float(f.value));
  }
  bool mayCross(const glm::vec4& s) const {
    const float lo = std::min(std::min(s.x, s.y), std::min(s.z, s.w)), hi = std::max(std::max(s.x, s.y), std::max(s.z, s.w));
    const float margin = 1e-5f * std::max(std::abs(lo), std::abs(hi));
    return std::any_of(values_.begin(), values_.end(), [&](float v) { return v >= lo - margin && v <= hi + margin; });
  }
  int32_t count() const { return int32_t(values_.size()); }

 private:
  std::vector<float> values_;
};

// The pixels a tet may shade: columns x0..x1, rows y0..y1 (inclusive; rows
// counted as Camera::project does).
struct TileBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
};

// The draws of a chunk with two pipelines, fewer than one per run of tets
// that share one: a tet may be drawn before tets that come earlier in the
// visibility order wherever none of them may shade a pixel it shades, since
// blending then meets every pixel's tets in the same order. Going through
// the tets in visibility order, each joins the earliest group of its
// pipeline (groups alternate between the two) that is not before any group
// already holding a tet on one of its tiles; the draws are then the groups
// in turn, each in visibility order (images bit-identical to one draw per
// run). SPX with the 8-point table (bench/specs/spx_tf8.json) at 512^2: 2043
// runs in 405 draws.
class DrawGroups {
 public:
  // Tiles of 64 x 64 per image (8 pixels at 512^2): at 512^2 smaller
  // tiles than 16 pixels cut SPX's and LOx post's 8-point draws by a fifth
  // and two fifths, while the tiles a large tet covers cost set-up time.
  DrawGroups(int width, int height)
      : tile_(std::max(4, (std::max(width, height) + 63) / 64)),
        columns_((width + tile_ - 1) / tile_),
        latest_(size_t(columns_) * ((height + tile_ - 1) / tile_), -1) {}
  // The group of the next tet (in visibility order): even groups draw with
  // the simple-tet pipeline, odd with the other.
  int add(const TileBox& b, bool simple) {
    int after = -1;
    forTiles(b, [&](int& latest) { after = std::max(after, latest); });
    int group = std::max(after, 0);
    if ((group % 2 == 0) != simple) ++group;
    forTiles(b, [group](int& latest) { latest = std::max(latest, group); });
    return group;
  }
  void clear() { std::fill(latest_.begin(), latest_.end(), -1); }

 private:
  template <class F>
  void forTiles(const TileBox& b, F f) {
    for (int y = b.y0 / tile_; y <= b.y1 / tile_; ++y)
      for (int x = b.x0 / tile_; x <= b.x1 / tile_; ++x) f(latest_[size_t(y) * columns_ + x]);
  }
  int tile_, columns_;  // tile size in pixels
  std::vector<int> latest_;  // per tile, the latest group holding a tet there
};

// Whether a tet may make a fragment: false when it lies wholly before the near
// or beyond the far plane, or when the bounding box of its projected corners,
// grown by more than the hull dilation of tet_project.comp (at most 1/8
// pixel) plus the rasterizer's snapping, holds no pixel's sample point (the
// rasterizer shades only those). A tet crossing the near plane covers the
// viewport (tet_project.comp).
class SampleCover {
 public:
  explicit SampleCover(const Camera& camera)
      : camera_(camera),
        ox_(camera.sampleOffset()),
        oy_(camera.bottomLeftOrigin() ? 1.0 - camera.sampleOffset() : camera.sampleOffset()) {}
  // box: the pixels the tet may shade (DrawGroups), the whole viewport for
  // one crossing the near plane.
  bool operator()(const glm::dvec3 p[4], const double z[4], TileBox& box) const {
    const double near = camera_.view().near, far = camera_.view().far;
    const auto all = [z](auto beyond) { return beyond(z[0]) && beyond(z[1]) && beyond(z[2]) && beyond(z[3]); };
    if (all([near](double d) { return d < near; }) || all([far](double d) { return d > far; })) return false;
    box = {0, 0, camera_.width() - 1, camera_.height() - 1};
    if (z[0] < near || z[1] < near || z[2] < near || z[3] < near) return true;
    glm::dvec2 lo(1e300), hi(-1e300);
    for (int k = 0; k < 4; ++k) {
      const glm::dvec3 q = camera_.project(p[k] + camera_.eye());
      lo = glm::min(lo, glm::dvec2(q));
      hi = glm::max(hi, glm::dvec2(q));
    }
    // A pixel whose sample point lies within kMargin of the box (clamped to the viewport).
    const auto first = [](double v, double offset) { return int(std::max(0.0, std::ceil(v - kMargin - offset))); };
    const auto last = [](double v, double offset, int n) { return int(std::min(n - 1.0, std::floor(v + kMargin - offset))); };
    box = {first(lo.x, ox_), first(lo.y, oy_), last(hi.x, ox_, camera_.width()), last(hi.y, oy_, camera_.height())};
    return box.x0 <= box.x1 && box.y0 <= box.y1;
  }

 private:
  static constexpr double kMargin = 0.25;
  const Camera& camera_;
  double ox_, oy_;
};

const vk::ShaderStageFlags kAllStages =
    vk::ShaderStageFlagBits::eCompute | vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment;
// The one descriptor set (pt_common.glsl, tet_project.comp, pt.vert): what
// the stages only read per tet as uniform texel buffers (lavapipe fetches a
// texel per lane in one load, a storage buffer float by float), the
// transfer-function table as a uniform buffer, the rest storage buffers.
constexpr vk::DescriptorType kBindingTypes[] = {
    vk::DescriptorType::eUniformTexelBuffer,  // 0: tets (Tet, nine texels each)
    vk::DescriptorType::eStorageBuffer,       // 1: visibility order
    vk::DescriptorType::eStorageBuffer,       // 2: vertices (written; drawn as vertex attributes)
    vk::DescriptorType::eStorageBuffer,       // 3: lines (written)
    vk::DescriptorType::eUniformBuffer,       // 4: transfer-function table
    vk::DescriptorType::eStorageBuffer,       // 5: Psi or pre-integrated table
    vk::DescriptorType::eUniformTexelBuffer,  // 6: lines (read)
    vk::DescriptorType::eUniformTexelBuffer,  // 7: lighting (shaders/shading.glsl; lit pipelines only)
    vk::DescriptorType::eUniformTexelBuffer,  // 8: tet normals (tetNormals; lit pipelines only)
};
constexpr uint32_t kBindings = std::size(kBindingTypes);
constexpr uint32_t kTetTexels = sizeof(GpuTet) / sizeof(glm::vec4), kLineTexels = sizeof(GpuTetLines) / sizeof(glm::vec4);

// InputError, naming the key, for objects the renderer cannot draw exactly
// (vk/object_pass.h): objects under interp=screen or integration=gouraud (no
// per-fragment segment), isosurfaces under tf=pre, more than kMaxIsosurfaces
// crossed in the fragments, and those the pass cannot mesh.
constexpr size_t kMaxIsosurfaces = 4;  // pt_objects.glsl's
void checkObjects(const Spec& spec, const SceneObjects& objects, const std::vector<Volume>& volumes,
                  const Approximations& a) {
  if (objects.empty()) return;
  const std::string src = spec.source.string();
  if (a.interp == Interpolation::Screen)
    throw InputError(src, "/renderer/approximations/interp",
                     "method pt stops each fragment's segment at the objects, and interp=screen gives it none; use "
                     "interp=perspective with objects, or method exact");
  if (a.integration == Integration::Gouraud)
    throw InputError(src, "/renderer/approximations/integration",
                     "method pt stops each fragment's segment at the objects, and gouraud integrates per vertex; use "
                     "another integration with objects, or method exact");
  size_t drawn = 0;
  for (const IsosurfaceField& f : objects.isosurfaces) {
    if (f.empty) continue;  // loadObjects warned: nothing to draw
    if (!gpu::crossedInVolume(f, volumes)) {  // drawn as an opaque mesh
      gpu::checkMeshedIsosurface(src, f, "method pt", "project", a.isosurface == IsosurfaceMesh::Split,
                                 "approximate the trilinear surface by the split's (--approx isosurface=split) ",
                                 "in the fragments of the field it projects");
      continue;
    }
    if (a.tf == TransferOrder::Pre)
      throw InputError(src, "/renderer/approximations/tf",
                       "method pt crosses isosurfaces on the fragment's scalar, which tf=pre does not keep; use tf=post "
                       "with isosurfaces, or method exact");
    if (++drawn > kMaxIsosurfaces)
      throw InputError(src, "/objects/" + std::to_string(f.object),
                       "method pt crosses at most " + std::to_string(kMaxIsosurfaces) +
                           " isosurfaces of the field it projects per frame; use method exact for more");
  }
}

}  // namespace

struct PtRenderer::Pipelines {
  std::vector<char> key;  // specialization constants + framebuffer format
  vk::raii::RenderPass renderPass{nullptr};
  vk::raii::DescriptorSetLayout setLayout{nullptr};
  vk::raii::PipelineLayout layout{nullptr};
  vk::raii::Pipeline compute{nullptr}, graphics{nullptr};
  vk::raii::Pipeline simple{nullptr};  // kSimpleTets = 1, where the settings have one
  vk::raii::DescriptorSetLayout objectsSetLayout{nullptr};  // set 1, with objects (vk/object_pass.h)
};

const PtRenderer::Pipelines& PtRenderer::pipelinesFor(const void* specConstants, size_t size, int fb, bool simple) {
  std::vector<char> key(static_cast<const char*>(specConstants), static_cast<const char*>(specConstants) + size);
  key.push_back(char(fb));
  key.push_back(char(simple));
  for (const auto& p : pipelines_)
    if (p->key == key) return *p;
  const vk::raii::Device& dev = context_->device();
  auto p = std::make_unique<Pipelines>();
  p->key = key;
  const vk::Format format = formatOf(FramebufferFormat(fb));

  // Render pass: load what is there (background, earlier chunks), keep it.
  vk::AttachmentDescription attachment({}, format, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eLoad,
                                       vk::AttachmentStoreOp::eStore, vk::AttachmentLoadOp::eDontCare,
                                       vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eColorAttachmentOptimal,
                                       vk::ImageLayout::eColorAttachmentOptimal);
  vk::AttachmentReference colorRef(0, vk::ImageLayout::eColorAttachmentOptimal);
  vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, colorRef);
  vk::SubpassDependency dependency(VK_SUBPASS_EXTERNAL, 0,
                                   vk::PipelineStageFlagBits::eColorAttachmentOutput | vk::PipelineStageFlagBits::eTransfer,
                                   vk::PipelineStageFlagBits::eColorAttachmentOutput,
                                   vk::AccessFlagBits::eColorAttachmentWrite | vk::AccessFlagBits::eTransferWrite,
                                   vk::AccessFlagBits::eColorAttachmentRead | vk::AccessFlagBits::eColorAttachmentWrite);
  p->renderPass = vk::raii::RenderPass(dev, vk::RenderPassCreateInfo({}, attachment, subpass, dependency));

  std::vector<vk::DescriptorSetLayoutBinding> bindings;
  for (uint32_t b = 0; b < kBindings; ++b) bindings.emplace_back(b, kBindingTypes[b], 1, kAllStages);
  p->setLayout = vk::raii::DescriptorSetLayout(dev, vk::DescriptorSetLayoutCreateInfo({}, bindings));
  const auto* sc = static_cast<const SpecConstants*>(specConstants);
  const bool gouraud = sc->integration == int32_t(Integration::Gouraud), shaded = sc->shaded != 0,
             objects = sc->objects != 0;
  std::vector<vk::DescriptorSetLayout> setLayouts = {*p->setLayout};
  if (objects) {
    p->objectsSetLayout = gpu::objectSetLayout(dev, vk::ShaderStageFlagBits::eFragment, vk::ShaderStageFlagBits::eVertex);
    setLayouts.push_back(*p->objectsSetLayout);
  }
  vk::PushConstantRange pushRange(kAllStages, 0, sizeof(PushConstants));
  p->layout = vk::raii::PipelineLayout(dev, vk::PipelineLayoutCreateInfo({}, setLayouts, pushRange));

  std::vector<vk::SpecializationMapEntry> entries;
  for (uint32_t i = 0; i < (objects ? kObjectSpecConstants : kSpecConstants); ++i) entries.emplace_back(i, 4 * i, 4);
  vk::SpecializationInfo specInfo(uint32_t(entries.size()), entries.data(), size, specConstants);
  // The variants (shaders/CMakeLists.txt): VKVR_SHADED where lit, VKVR_OBJECTS with objects.
  using Spirv = std::span<const uint32_t>;
  const auto pick = [shaded, objects](Spirv plain, Spirv lit, Spirv withObjects, Spirv litWithObjects) {
    return objects ? (shaded ? litWithObjects : withObjects) : (shaded ? lit : plain);
  };
  vk::raii::ShaderModule compModule =
      shaderModule(*context_, gouraud ? spirv::ktet_project_gouraud_comp : spirv::ktet_project_comp);
  vk::raii::ShaderModule vertModule = shaderModule(
      *context_, pick(spirv::kpt_vert, spirv::kpt_shaded_vert, spirv::kpt_objects_vert, spirv::kpt_objects_shaded_vert));
  vk::raii::ShaderModule fragModule = shaderModule(
      *context_, pick(spirv::kpt_frag, spirv::kpt_shaded_frag, spirv::kpt_objects_frag, spirv::kpt_objects_shaded_frag));
  vk::raii::ShaderModule simpleModule =
      shaderModule(*context_, pick(spirv::kpt_simple_frag, spirv::kpt_simple_shaded_frag, spirv::kpt_simple_objects_frag,
                                   spirv::kpt_simple_objects_shaded_frag));
  const vk::ComputePipelineCreateInfo computeInfo(
      {}, {{}, vk::ShaderStageFlagBits::eCompute, *compModule, "main", &specInfo}, *p->layout);

  vk::PipelineShaderStageCreateInfo stages[2] = {
      {{}, vk::ShaderStageFlagBits::eVertex, *vertModule, "main", &specInfo},
      {{}, vk::ShaderStageFlagBits::eFragment, *fragModule, "main", &specInfo}};
  vk::PipelineShaderStageCreateInfo simpleStages[2] = {
      stages[0], {{}, vk::ShaderStageFlagBits::eFragment, *simpleModule, "main", &specInfo}};
  // pt.vert's inputs: the four vec4 of a GpuVertex.
  const vk::VertexInputBindingDescription vertexBinding(0, sizeof(GpuVertex), vk::VertexInputRate::eVertex);
  std::array<vk::VertexInputAttributeDescription, 4> vertexAttributes;
  for (uint32_t i = 0; i < 4; ++i)
    vertexAttributes[i] = vk::VertexInputAttributeDescription(i, 0, vk::Format::eR32G32B32A32Sfloat, uint32_t(i * sizeof(glm::vec4)));
  vk::PipelineVertexInputStateCreateInfo vertexInput({}, vertexBinding, vertexAttributes);
  vk::PipelineInputAssemblyStateCreateInfo assembly({}, vk::PrimitiveTopology::eTriangleList);
  // Viewport and scissor are dynamic: one pipeline serves every image size.
  vk::PipelineViewportStateCreateInfo viewportState({}, 1, nullptr, 1, nullptr);
  const vk::DynamicState dynamicStates[2] = {vk::DynamicState::eViewport, vk::DynamicState::eScissor};
  vk::PipelineDynamicStateCreateInfo dynamic({}, dynamicStates);
  vk::PipelineRasterizationStateCreateInfo raster({}, false, false, vk::PolygonMode::eFill, vk::CullModeFlagBits::eNone,
                                                  vk::FrontFace::eCounterClockwise, false, 0, 0, 0, 1.0f);
  vk::PipelineMultisampleStateCreateInfo multisample({}, vk::SampleCountFlagBits::e1);
  // Back to front: colour = src + src.a * dst, alpha (transmittance) = src.a * dst.
  vk::PipelineColorBlendAttachmentState blend(true, vk::BlendFactor::eOne, vk::BlendFactor::eSrcAlpha, vk::BlendOp::eAdd,
                                              vk::BlendFactor::eZero, vk::BlendFactor::eSrcAlpha, vk::BlendOp::eAdd,
                                              vk::ColorComponentFlagBits::eR | vk::ColorComponentFlagBits::eG |
                                                  vk::ColorComponentFlagBits::eB | vk::ColorComponentFlagBits::eA);
  vk::PipelineColorBlendStateCreateInfo blendState({}, false, vk::LogicOp::eCopy, blend);
  const vk::GraphicsPipelineCreateInfo graphicsInfo({}, stages, &vertexInput, &assembly, nullptr, &viewportState, &raster,
                                                    &multisample, nullptr, &blendState, &dynamic, *p->layout,
                                                    *p->renderPass, 0);
  vk::GraphicsPipelineCreateInfo simpleInfo = graphicsInfo;
  simpleInfo.setStages(simpleStages);
  // Each pipeline compiles on its own thread (lavapipe compiles on the
  // calling one), through the cache kept on disk (pipeline_cache.h).
  const vk::raii::PipelineCache& cache = pipelineCache_->cache();
  auto computeMade = std::async(std::launch::async, [&] { return vk::raii::Pipeline(dev, cache, computeInfo); });
  std::future<vk::raii::Pipeline> simpleMade;
  if (simple) simpleMade = std::async(std::launch::async, [&] { return vk::raii::Pipeline(dev, cache, simpleInfo); });
  p->graphics = vk::raii::Pipeline(dev, cache, graphicsInfo);
  p->compute = computeMade.get();
  if (simple) p->simple = simpleMade.get();
  pipelineCache_->save();
  pipelines_.push_back(std::move(p));
  return *pipelines_.back();
}

struct PtRenderer::Buffers {
  Buffer tets, order, vertices, lines, indirect, indices, pixels, lighting, normals;
  const uint32_t* indexPattern = nullptr;  // kFanIndices or kHullIndices, repeated in `indices`
  uint32_t indexedTets = 0;                // for this many tets
};

PtRenderer::PtRenderer(const std::string& device, FramebufferAccess access, const std::filesystem::path& cacheFolder)
    : context_(std::make_unique<Context>(device)),
      access_(access),
      pipelineCache_(std::make_unique<PipelineCache>(*context_, cacheFolder)),
      buffers_(std::make_unique<Buffers>()) {}
PtRenderer::~PtRenderer() = default;
std::string PtRenderer::deviceName() const { return context_->info().name; }
// Two vec4 per point in pt_common.glsl's TransferTable.
size_t PtRenderer::maxTransferFunctionPoints() const {
  return context_->limits().maxUniformBufferRange / (2 * sizeof(glm::vec4));
}

PtResult PtRenderer::render(const Spec& spec, const std::vector<Volume>& volumes, const Approximations& a) {
  return render(spec, volumes, spec.objects.empty() ? SceneObjects{} : loadObjects(spec, volumes), a);
}

PtResult PtRenderer::render(const Spec& spec, const std::vector<Volume>& volumes, const SceneObjects& objects,
                            const Approximations& a) {
  const Context& ctx = *context_;
  checkSupported(spec, a, maxTransferFunctionPoints());
  checkObjects(spec, objects, volumes, a);
  const vk::raii::Device& dev = ctx.device();
  const auto start = Clock::now();
  PtResult result;
  PtStats& st = result.stats;

  const Camera camera(spec.view, spec.image);
  const int W = camera.width(), H = camera.height();

  // The pipelines, made on another thread while this one merges, sorts and
  // sets up: their creation is the driver's shader compilation (on lavapipe
  // most of a first frame).
  std::vector<glm::vec4> tf;
  float tauMax = 0.0f;
  for (const auto& pt : spec.transfer_function.points) {
    tf.push_back(glm::vec4(float(pt.s), 0, 0, 0));
    tf.push_back(glm::vec4(glm::vec3(pt.color), float(pt.extinction)));
    tauMax = std::max(tauMax, float(pt.extinction));
  }
  const int psiN = a.integration == Integration::Psi ? a.tableSize : 2;
  const bool simplePipeline = hasSimplePipeline(a);
  const IsosurfaceCrossings crossings(objects, volumes);
  const SpecConstants sc{int32_t(a.integration), a.tf == TransferOrder::Pre, a.interp == Interpolation::Screen,
                         a.opacity == OpacityModel::Linear, int32_t(spec.optical_model.model),
                         int32_t(spec.optical_model.glow), psiN, a.quantizeVertexColors, std::max(tauMax, 1e-30f),
                         camera.perspective(), int32_t(tf.size()), isShaded(spec, volumes),
                         a.objects == ObjectDepth::DepthTest, crossings.count(), !objects.empty()};
  std::future<const Pipelines*> pipelinesMade = std::async(std::launch::async, [this, sc, &a, simplePipeline, &st] {
    const auto made = Clock::now();
    const Pipelines* p = &pipelinesFor(&sc, sizeof(sc), int(a.framebuffer), simplePipeline);
    st.pipelineMs = msSince(made);
    return p;
  });

  const MergedMesh mesh = merge(volumes);
  const uint32_t nTets = uint32_t(mesh.tets.size());
  st.tets = nTets;
  // The stages read the tets and their lines as texel buffers (kBindingTypes).
  const uint64_t maxTexels = ctx.limits().maxTexelBufferElements;
  if (uint64_t(kTetTexels) * nTets > maxTexels)
    throw InputError(spec.source.string(), "/volumes",
                     "the projected-tetrahedra renderer takes at most " + std::to_string(maxTexels / kTetTexels) +
                         " tetrahedra on this device (the size of its texel buffers); got " + std::to_string(nTets) +
                         "; use method exact");

  // Stage 1: visibility order.
  auto t0 = Clock::now();
  const Viewpoint viewpoint{camera.eye(), camera.w(), camera.perspective()};
  SortResult sorted = visibilityOrder(a.sort, mesh.points, mesh.tets, mesh.topology, viewpoint);
  st.sortMs = msSince(t0);
  st.cyclesBroken = sorted.cyclesBroken;

  t0 = Clock::now();
  // Per-tet data, relative to the eye so that float keeps the precision,
  // written straight into the mapped texel buffer; which tets the simple-tet
  // pipeline may draw; which cover a sample point.
  const auto storage = vk::BufferUsageFlagBits::eStorageBuffer;
  Buffer& tetBuf = ensureSize(buffers_->tets, ctx, sizeof(GpuTet) * std::max<size_t>(nTets, 1),
                           vk::BufferUsageFlagBits::eUniformTexelBuffer, true);
  GpuTet* const gpuTets = tetBuf.data<GpuTet>();
  if (nTets == 0) *gpuTets = GpuTet{};
  std::vector<uint8_t> simpleTet(nTets, 0), drawn(nTets, 0);
  std::vector<TileBox> boxes(nTets);
  const SimpleTetTest isSimple(spec, a);
  const SampleCover covers(camera);
  const bool orthographicRays = !camera.perspective() && a.tf != TransferOrder::Pre;  // kOrthographicRays
  const bool perspectiveRays = camera.perspective() && a.tf != TransferOrder::Pre;   // kPerspectiveRays
  const double ox = camera.sampleOffset(), oy = camera.bottomLeftOrigin() ? 1.0 - ox : ox;
  const double dx = (spec.view.right - spec.view.left) / W, dy = -(spec.view.top - spec.view.bottom) / H;
  const PixelRays rays{camera.u(), camera.v(), camera.w(), spec.view.left - (0.5 - ox) * dx, dx,
                              spec.view.top - (0.5 - oy) * dy, dy};
  std::atomic<int64_t> clippedTets{0};
  parallelRanges(nTets, [&](uint32_t begin, uint32_t end) {
    int64_t clippedHere = 0;
    for (uint32_t t = begin; t < end; ++t) {
      glm::dvec3 p[4];
      double z[4];
      bool clipped = false;
      for (int k = 0; k < 4; ++k) {
        p[k] = mesh.points[size_t(mesh.tets[t][k])] - camera.eye();
        gpuTets[t].p[k] = glm::vec4(glm::vec3(p[k]), 0.0f);
        z[k] = glm::dot(p[k], -camera.w());
        clipped |= z[k] < spec.view.near;
      }
      clippedHere += clipped;
      const glm::vec4& s = mesh.cornerScalars[t];
      for (int k = 0; k < 4; ++k) gpuTets[t].p[k].w = s[k];
      const std::array<glm::dvec4, 4> faces = orientedFacePlanes(p);
      // Face k's plane over its value at corner k is corner k's barycentric
      // coordinate (1 there, 0 on the face).
      double height[4];
      for (int k = 0; k < 4; ++k) height[k] = glm::dot(glm::dvec3(faces[size_t(k)]), p[k]) + faces[size_t(k)].w;
      if (orthographicRays || perspectiveRays) {
        std::array<glm::dvec4, 4> barycentric;
        for (int k = 0; k < 4; ++k) barycentric[size_t(k)] = faces[size_t(k)] / height[k];
        if (orthographicRays) orthographicRayTet(faces, barycentric, s, rays, gpuTets[t].ray);
        else perspectiveRayTet(faces, barycentric, s, rays, spec.view.view_plane_distance, gpuTets[t].ray);
      } else {
        for (int k = 0; k < 4; ++k) {
          gpuTets[t].ray[k] = glm::vec4(faces[size_t(k)]);
          gpuTets[t].ray[4][k] = float(1.0 / height[k]);
        }
      }
      simpleTet[t] = simplePipeline && isSimple(p, z, s) && !crossings.mayCross(s);
      drawn[t] = covers(p, z, boxes[t]);
    }
    clippedTets += clippedHere;
  });
  st.clippedTets = clippedTets;
  // The visibility order of the tets that are drawn.
  std::vector<uint32_t> drawOrder;
  drawOrder.reserve(nTets);
  for (uint32_t t : sorted.order)
    if (drawn[t]) drawOrder.push_back(t);
  st.culledTets = int64_t(nTets) - int64_t(drawOrder.size());
  const uint32_t nDrawn = uint32_t(drawOrder.size());

  const std::vector<float> psiValues = a.integration == Integration::PreIntegrated ? preintegrated(spec, mesh, a.tableSize)
                                                                                   : psiTable(psiN);

  Buffer& orderBuf = ensureSize(buffers_->order, ctx, 4 * std::max<size_t>(nDrawn, 1), storage, true);
  Buffer tfBuf(ctx, sizeof(glm::vec4) * tf.size(), vk::BufferUsageFlagBits::eUniformBuffer, true);
  std::memcpy(tfBuf.mapped, tf.data(), sizeof(glm::vec4) * tf.size());
  Buffer psiBuf(ctx, 4 * psiValues.size(), storage, true);
  std::memcpy(psiBuf.mapped, psiValues.data(), 4 * psiValues.size());
  // Lit: the lights and the tets' normals (a texel each where unlit, unread).
  const auto texelUsage = vk::BufferUsageFlagBits::eUniformTexelBuffer;
  const std::vector<glm::vec4> lighting = sc.shaded || gpu::objectsLit(objects) ? gpu::lightingTexels(illuminationOf(spec.lighting, camera.w()), camera.eye())
                                                    : std::vector<glm::vec4>(1, glm::vec4(0.0f));
  const std::vector<glm::vec4> normals = sc.shaded ? tetNormals(spec, volumes) : std::vector<glm::vec4>(1, glm::vec4(0.0f));
  Buffer& lightingBuf = ensureSize(buffers_->lighting, ctx, sizeof(glm::vec4) * lighting.size(), texelUsage, true);
  std::memcpy(lightingBuf.mapped, lighting.data(), sizeof(glm::vec4) * lighting.size());
  Buffer& normalBuf = ensureSize(buffers_->normals, ctx, sizeof(glm::vec4) * std::max<size_t>(normals.size(), 1), texelUsage, true);
  if (!normals.empty()) std::memcpy(normalBuf.mapped, normals.data(), sizeof(glm::vec4) * normals.size());
  const uint32_t chunkTets = uint32_t(std::max<uint64_t>(1, std::min<uint64_t>({nDrawn, kChunkTets, maxTexels / kLineTexels})));
  const uint32_t chunks = (nDrawn + chunkTets - 1) / chunkTets;
  Buffer& vertBuf = ensureSize(buffers_->vertices, ctx, sizeof(GpuVertex) * kSlotsPerTet * chunkTets,
                            storage | vk::BufferUsageFlagBits::eVertexBuffer, false);
  Buffer& linesBuf = ensureSize(buffers_->lines, ctx, sizeof(GpuTetLines) * chunkTets,
                             storage | vk::BufferUsageFlagBits::eUniformTexelBuffer, false);
  // The draws: per chunk, one per group of tets (DrawGroups) where both
  // pipelines draw, the chunk's tets reordered group by group.
  std::vector<DrawCommand> draws;
  std::vector<uint32_t> chunkFirstDraw;
  std::vector<bool> drawSimple;
  const std::span<const uint32_t> tetIndices = interpolatesVertices(a) ? std::span<const uint32_t>(kFanIndices)
                                                                       : std::span<const uint32_t>(kHullIndices);
  const uint32_t indicesPerTet = uint32_t(tetIndices.size());
  DrawGroups groups(W, H);
  std::vector<int> groupOf;
  std::vector<uint32_t> grouped;
  for (uint32_t c = 0; c < chunks; ++c) {
    const uint32_t first = c * chunkTets, end = std::min(nDrawn, first + chunkTets);
    chunkFirstDraw.push_back(uint32_t(draws.size()));
    uint32_t simpleHere = 0;
    for (uint32_t i = first; i < end; ++i) {
      simpleHere += simpleTet[drawOrder[i]];
      st.pipelineRuns += i == first || simpleTet[drawOrder[i]] != simpleTet[drawOrder[i - 1]];
    }
    st.simpleTets += simpleHere;
    if (simpleHere == 0 || simpleHere == end - first) {
      draws.push_back({indicesPerTet * (end - first), 1, 0, 0, 0});
      drawSimple.push_back(simpleHere != 0);
      continue;
    }
    groups.clear();
    groupOf.resize(end - first);
    int nGroups = 0;
    for (uint32_t i = first; i < end; ++i) {
      groupOf[i - first] = groups.add(boxes[drawOrder[i]], simpleTet[drawOrder[i]]);
      nGroups = std::max(nGroups, groupOf[i - first] + 1);
    }
    // Group by group (a counting sort, stable: each group in visibility order).
    std::vector<uint32_t> groupStart(size_t(nGroups) + 1, 0);
    for (int g : groupOf) ++groupStart[size_t(g) + 1];
    for (int g = 0; g < nGroups; ++g) groupStart[size_t(g) + 1] += groupStart[size_t(g)];
    for (int g = 0; g < nGroups; ++g)
      if (groupStart[size_t(g) + 1] > groupStart[size_t(g)])
        draws.push_back({indicesPerTet * (groupStart[size_t(g) + 1] - groupStart[size_t(g)]), 1,
                         indicesPerTet * groupStart[size_t(g)], 0, 0}),
            drawSimple.push_back(g % 2 == 0);
    grouped.resize(end - first);
    for (uint32_t i = first; i < end; ++i) grouped[groupStart[size_t(groupOf[i - first])]++] = drawOrder[i];
    std::copy(grouped.begin(), grouped.end(), drawOrder.begin() + first);
  }
  st.draws = int64_t(draws.size());
  if (nDrawn) std::memcpy(orderBuf.mapped, drawOrder.data(), 4 * size_t(nDrawn));
  Buffer& indirectBuf = ensureSize(buffers_->indirect, ctx, sizeof(DrawCommand) * std::max<size_t>(draws.size(), 1),
                                vk::BufferUsageFlagBits::eIndirectBuffer, true);
  if (!draws.empty()) std::memcpy(indirectBuf.mapped, draws.data(), sizeof(DrawCommand) * draws.size());
  // Indexed: lavapipe shades each of a tet's five vertices once, not once per triangle.
  // The indices are the same every frame: written again only for another
  // pattern or more tets (a larger buffer is a new one).
  Buffer& indexBuf = ensureSize(buffers_->indices, ctx, 4 * indicesPerTet * chunkTets, vk::BufferUsageFlagBits::eIndexBuffer, true);
  if (buffers_->indexPattern != tetIndices.data() || buffers_->indexedTets < chunkTets) {
    for (uint32_t t = 0; t < chunkTets; ++t)
      for (uint32_t i = 0; i < indicesPerTet; ++i)
        static_cast<uint32_t*>(indexBuf.mapped)[indicesPerTet * t + i] = kSlotsPerTet * t + tetIndices[i];
    buffers_->indexPattern = tetIndices.data();
    buffers_->indexedTets = chunkTets;
  }

  // Framebuffer: the background goes in first (per pixel, alpha holds the
  // transmittance, 1), the tets blend over it. Where the device blends into a
  // linear, host-visible image (lavapipe does), the background is written and
  // the picture read in place (FramebufferAccess); otherwise both go through a
  // buffer and a copy (on lavapipe the direct way is ~10 % faster at 1024^2).
  gpu::Framebuffer fb(ctx, camera, formatOf(a.framebuffer), vk::ImageUsageFlagBits::eColorAttachment,
                      vk::FormatFeatureFlagBits::eColorAttachmentBlend, access_, buffers_->pixels);
  fb.writeBackground(spec.background);
  std::optional<gpu::ObjectPass> objectPass;  // the opaque meshes, drawn first; what the fragments read of the objects
  if (sc.objects) {
    if (!opaqueMesh_ || opaqueMesh_->format != formatOf(a.framebuffer))
      opaqueMesh_ = std::make_unique<gpu::OpaqueMeshPipeline>(ctx, pipelineCache_->cache(), formatOf(a.framebuffer));
  }
  st.deviceBytes = tetBuf.size + orderBuf.size + tfBuf.size + psiBuf.size + vertBuf.size + linesBuf.size +
                   indirectBuf.size + indexBuf.size + lightingBuf.size + normalBuf.size + fb.bytes();

  const auto waitStart = Clock::now();
  const Pipelines& pipes = *pipelinesMade.get();
  st.pipelineWaitMs = msSince(waitStart);
  const auto& renderPass = pipes.renderPass;
  const auto& layout = pipes.layout;
  const auto& computePipeline = pipes.compute;
  const auto& graphicsPipeline = pipes.graphics;
  if (sc.objects) {
    objectPass.emplace(ctx, *opaqueMesh_, *pipes.objectsSetLayout, camera, objects, volumes, lightingBuf, fb.view());
    st.deviceBytes += objectPass->bytes();
  }
  const vk::ShaderStageFlags allStages = kAllStages;
  const vk::Rect2D scissor({0, 0}, {uint32_t(W), uint32_t(H)});
  vk::raii::Framebuffer framebuffer(dev, vk::FramebufferCreateInfo({}, *renderPass, *fb.view(), uint32_t(W), uint32_t(H), 1));

  // Descriptors: one set for all three stages.
  std::vector<vk::DescriptorPoolSize> poolSizes;
  for (vk::DescriptorType type : kBindingTypes) {
    auto same = std::find_if(poolSizes.begin(), poolSizes.end(), [type](const auto& p) { return p.type == type; });
    if (same == poolSizes.end()) poolSizes.emplace_back(type, 1);
    else ++same->descriptorCount;
  }
  vk::raii::DescriptorPool pool(dev, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, poolSizes));
  vk::raii::DescriptorSets sets(dev, vk::DescriptorSetAllocateInfo(*pool, *pipes.setLayout));
  const vk::Buffer bufs[kBindings] = {*tetBuf.buffer, *orderBuf.buffer, *vertBuf.buffer, *linesBuf.buffer,
                                      *tfBuf.buffer,  *psiBuf.buffer,   *linesBuf.buffer, *lightingBuf.buffer,
                                      *normalBuf.buffer};
  auto texels = [&dev](const Buffer& b) {
    return vk::raii::BufferView(dev, vk::BufferViewCreateInfo({}, *b.buffer, vk::Format::eR32G32B32A32Sfloat, 0, VK_WHOLE_SIZE));
  };
  const vk::raii::BufferView tetTexels = texels(tetBuf), lineTexels = texels(linesBuf), lightingView = texels(lightingBuf),
                             normalView = texels(normalBuf);
  const vk::BufferView views[kBindings] = {*tetTexels, {}, {}, {}, {}, {}, *lineTexels, *lightingView, *normalView};
  std::vector<vk::DescriptorBufferInfo> infos;
  for (auto b : bufs) infos.emplace_back(b, 0, VK_WHOLE_SIZE);
  std::vector<vk::WriteDescriptorSet> writes;
  for (uint32_t b = 0; b < kBindings; ++b)
    writes.emplace_back(*sets[0], b, 0, 1, kBindingTypes[b], nullptr, &infos[b], &views[b]);
  dev.updateDescriptorSets(writes, {});

  PushConstants pc{};
  pc.u = glm::vec4(glm::vec3(camera.u()), 0);
  pc.v = glm::vec4(glm::vec3(camera.v()), 0);
  pc.w = glm::vec4(glm::vec3(camera.w()), 0);
  pc.window = glm::vec4(float(spec.view.left), float(spec.view.right), float(spec.view.bottom), float(spec.view.top));
  pc.viewport = glm::vec4(float(W), float(H), float(0.5 - ox), float(0.5 - oy));
  pc.depthRange = glm::vec4(float(spec.view.near), float(spec.view.far), float(spec.view.view_plane_distance), 0.0f);
  pc.counts = glm::uvec4(0, 0, uint32_t(spec.transfer_function.points.size()), 0);

  const bool timestamps = ctx.limits().timestampComputeAndGraphics;
  const uint32_t queries = 4 * std::max(chunks, 1u) + 2;
  vk::raii::QueryPool queryPool(dev, vk::QueryPoolCreateInfo({}, vk::QueryType::eTimestamp, queries));
  st.setupMs = msSince(t0) - st.pipelineWaitMs;

  const auto t1 = Clock::now();
  ctx.submitAndWait([&](const vk::raii::CommandBuffer& cb) {
    cb.resetQueryPool(*queryPool, 0, queries);
    fb.recordUpload(cb, vk::ImageLayout::eColorAttachmentOptimal, vk::PipelineStageFlagBits::eColorAttachmentOutput,
                    vk::AccessFlagBits::eColorAttachmentRead | vk::AccessFlagBits::eColorAttachmentWrite);
    if (objectPass) objectPass->record(cb);
    for (uint32_t c = 0; c < chunks; ++c) {
      pc.counts.x = c * chunkTets;
      pc.counts.y = std::min(chunkTets, nDrawn - c * chunkTets);
      cb.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queryPool, 4 * c);
      cb.bindPipeline(vk::PipelineBindPoint::eCompute, *computePipeline);
      cb.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *layout, 0, {*sets[0]}, {});
      cb.pushConstants<PushConstants>(*layout, allStages, 0, pc);
      cb.dispatch((pc.counts.y + 63) / 64, 1, 1);
      cb.writeTimestamp(vk::PipelineStageFlagBits::eComputeShader, *queryPool, 4 * c + 1);
      vk::MemoryBarrier written(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eShaderRead);
      cb.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eVertexShader, {}, written,
                         {}, {});
      cb.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queryPool, 4 * c + 2);
      cb.beginRenderPass(vk::RenderPassBeginInfo(*renderPass, *framebuffer, scissor), vk::SubpassContents::eInline);
      cb.setViewport(0, vk::Viewport(0, 0, float(W), float(H), 0, 1));
      cb.setScissor(0, scissor);
      cb.bindDescriptorSets(vk::PipelineBindPoint::eGraphics, *layout, 0, {*sets[0]}, {});
      if (objectPass) cb.bindDescriptorSets(vk::PipelineBindPoint::eGraphics, *layout, 1, {objectPass->rendererSet()}, {});
      cb.bindIndexBuffer(*indexBuf.buffer, 0, vk::IndexType::eUint32);
      cb.bindVertexBuffers(0, {*vertBuf.buffer}, {vk::DeviceSize(0)});
      const uint32_t drawEnd = c + 1 < chunks ? chunkFirstDraw[c + 1] : uint32_t(draws.size());
      for (uint32_t d = chunkFirstDraw[c]; d < drawEnd; ++d) {
        if (d == chunkFirstDraw[c] || drawSimple[d] != drawSimple[d - 1])
          cb.bindPipeline(vk::PipelineBindPoint::eGraphics, drawSimple[d] ? *pipes.simple : *graphicsPipeline);
        cb.drawIndexedIndirect(*indirectBuf.buffer, sizeof(DrawCommand) * d, 1, sizeof(DrawCommand));
      }
      cb.endRenderPass();
      cb.writeTimestamp(vk::PipelineStageFlagBits::eColorAttachmentOutput, *queryPool, 4 * c + 3);
      // The next chunk's classification overwrites the vertices this draw read.
      vk::MemoryBarrier consumed(vk::AccessFlagBits::eShaderRead, vk::AccessFlagBits::eShaderWrite);
      cb.pipelineBarrier(vk::PipelineStageFlagBits::eVertexShader | vk::PipelineStageFlagBits::eFragmentShader,
                         vk::PipelineStageFlagBits::eComputeShader, {}, consumed, {}, {});
    }
    const uint32_t q = 4 * std::max(chunks, 1u);
    cb.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queryPool, q);
    fb.recordDownload(cb, vk::ImageLayout::eColorAttachmentOptimal, vk::PipelineStageFlagBits::eColorAttachmentOutput,
                      vk::AccessFlagBits::eColorAttachmentWrite);
    cb.writeTimestamp(vk::PipelineStageFlagBits::eTransfer, *queryPool, q + 1);
  });
  const double gpuMs = msSince(t1);

  if (timestamps) {
    const double period = ctx.limits().timestampPeriod * 1e-6;  // ms per tick
    auto [res, ticks] = queryPool.getResults<uint64_t>(0, queries, sizeof(uint64_t) * queries, sizeof(uint64_t),
                                                       vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
    (void)res;
    for (uint32_t c = 0; c < chunks; ++c) {
      st.classifyMs += double(ticks[4 * c + 1] - ticks[4 * c]) * period;
      st.rasterMs += double(ticks[4 * c + 3] - ticks[4 * c + 2]) * period;
    }
    const uint32_t q = 4 * std::max(chunks, 1u);
    st.readbackMs = double(ticks[q + 1] - ticks[q]) * period;
  } else {
    st.rasterMs = gpuMs;
  }

  // Read back: alpha = 1 - transmittance; rows as the image origin says.
  const auto t2 = Clock::now();
  result.image = fb.readBack();
  st.readbackMs += msSince(t2);
  st.totalMs = msSince(start);
  return result;
}

std::string rendererAttribute(const Approximations& settings, const std::string& device, const std::string& version,
                              const PtStats& stats) {
  nlohmann::json j;
  j["method"] = "pt";
  j["approximations"] = toJson(settings);
  j["device"] = device;
  j["version"] = version;
  j["tets"] = stats.tets;
  j["visibility_cycles_broken"] = stats.cyclesBroken;
  j["near_plane_clipped_tets"] = stats.clippedTets;
  return j.dump();
}

}  // namespace vkvr::pt
