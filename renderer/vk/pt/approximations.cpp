#include "vk/pt/approximations.h"

#include <nlohmann/json.hpp>

#include "util/error.h"

namespace vkvr::pt {

const std::vector<ApproximationKey>& approximationKeys() {
  static const std::vector<ApproximationKey> keys = {
      {"integration", "exact|psi:N|preint:N|average|gouraud",
       "segment integral: closed form per fragment; Moreland-Angel Psi table NxN (N<=4096); full pre-integration "
       "table (Roettger) of NxNxN front scalar x back scalar x length samples, N<=128, tf=post and opacity=exp only; "
       "constant tau and colour from front/back means; Shirley-Tuchman colour and opacity at the thick vertex"},
      {"tf", "post|pre", "transfer function applied after interpolating the scalar, or to the vertices"},
      {"interp", "perspective|screen", "front/back values reconstructed per fragment, or screen-linear"},
      {"framebuffer", "rgba32f|rgba16f|rgba8", "compositing framebuffer format"},
      {"opacity", "exp|linear", "segment opacity 1-exp(-tau l), or tau l clamped to 1"},
      {"sort", "mpvonc|centroid|none", "visibility order: Williams 1992 MPVONC, centroid depth, mesh order"},
      {"point_light", "exact|centroid",
       "lit specs: point lights refused (their direction varies along each segment; method exact integrates it), "
       "or each tet lit from its centroid, the direction constant along its segments"},
      {"objects", "exact|depth_test",
       "opaque meshes: each segment ends at the surface, or (VTK's choice) a fragment whose segment starts behind the "
       "surface is dropped and the others keep their whole segment"},
      {"isosurface", "exact|split",
       "opaque isosurfaces of a trilinear grid PT does not project: refused, or drawn as the marching-tetrahedra "
       "surface of the lattice's tet split (the trilinear surface approximated)"},
      {"preset", "vtk", "VTK's vtkProjectedTetrahedraMapper choices (other keys override)"},
  };
  return keys;
}

std::string approximationHelp() {
  return gpu::approximationHelp(approximationKeys(),
                                "integration=exact,tf=post,interp=perspective,framebuffer=rgba32f,opacity=exp,sort=mpvonc,"
                                "point_light=exact,objects=exact,isosurface=exact");
}

namespace {

[[noreturn]] void badValue(const std::string& source, const std::string& key, const std::string& value) {
  gpu::badValue(approximationKeys(), source, key, value);
}

// "psi:64" -> 64; N must be an integer in [2, max] (psi: 4096; preint: 128,
// its N^3 table of four floats is then 32 MiB).
int tableSize(const std::string& source, const std::string& value, size_t colon, int max) {
  return gpu::integerSetting(source, "integration", value, value.substr(colon + 1), 2, max, "table size");
}

}  // namespace

Approximations parseApproximations(const std::map<std::string, std::string>& settings,
                                   const std::string& source) {
  gpu::checkKeys(settings, approximationKeys(), source);

  Approximations a;
  if (auto it = settings.find("preset"); it != settings.end()) {
    if (it->second != "vtk") badValue(source, "preset", it->second);
    // vtkOpenGLProjectedTetrahedraMapper: TF at the vertices (8-bit), colour and
    // attenuation averaged at the thick vertex and interpolated in screen space,
    // exp per fragment, centroid sort, float framebuffer.
    a.integration = Integration::Average;
    a.tf = TransferOrder::Pre;
    a.interp = Interpolation::Screen;
    a.sort = VisibilitySort::Centroid;
    a.quantizeVertexColors = true;
  }
  for (const auto& [key, value] : settings) {
    if (key == "integration") {
      a.tableSize = 0;
      if (value == "exact") a.integration = Integration::Exact;
      else if (value == "average") a.integration = Integration::Average;
      else if (value == "gouraud") a.integration = Integration::Gouraud;
      else if (value.rfind("psi:", 0) == 0) a.integration = Integration::Psi, a.tableSize = tableSize(source, value, 3, 4096);
      else if (value.rfind("preint:", 0) == 0)
        a.integration = Integration::PreIntegrated, a.tableSize = tableSize(source, value, 6, 128);
      else badValue(source, key, value);
    } else if (key == "tf") {
      if (value == "post") a.tf = TransferOrder::Post;
      else if (value == "pre") a.tf = TransferOrder::Pre;
      else badValue(source, key, value);
    } else if (key == "interp") {
      if (value == "perspective") a.interp = Interpolation::Perspective;
      else if (value == "screen") a.interp = Interpolation::Screen;
      else badValue(source, key, value);
    } else if (key == "framebuffer") {
      if (value == "rgba32f") a.framebuffer = FramebufferFormat::Rgba32f;
      else if (value == "rgba16f") a.framebuffer = FramebufferFormat::Rgba16f;
      else if (value == "rgba8") a.framebuffer = FramebufferFormat::Rgba8;
      else badValue(source, key, value);
    } else if (key == "opacity") {
      if (value == "exp") a.opacity = OpacityModel::Exp;
      else if (value == "linear") a.opacity = OpacityModel::Linear;
      else badValue(source, key, value);
    } else if (key == "sort") {
      if (value == "mpvonc") a.sort = VisibilitySort::Mpvonc;
      else if (value == "centroid") a.sort = VisibilitySort::Centroid;
      else if (value == "none") a.sort = VisibilitySort::None;
      else badValue(source, key, value);
    } else if (key == "point_light") {
      if (value == "exact") a.pointLight = PointLight::Exact;
      else if (value == "centroid") a.pointLight = PointLight::Centroid;
      else badValue(source, key, value);
    } else if (key == "isosurface") {
      if (value == "exact") a.isosurface = IsosurfaceMesh::Exact;
      else if (value == "split") a.isosurface = IsosurfaceMesh::Split;
      else badValue(source, key, value);
    } else if (key == "objects") {
      if (value == "exact") a.objects = ObjectDepth::Exact;
      else if (value == "depth_test") a.objects = ObjectDepth::DepthTest;
      else badValue(source, key, value);
    }
  }
  return a;
}

std::map<std::string, std::string> splitApproximationList(const std::string& list) {
  return gpu::splitApproximationList(list, approximationKeys());
}

nlohmann::json toJson(const Approximations& a) {
  nlohmann::json j;
  const char* integ[] = {"exact", "psi", "preint", "average", "gouraud"};
  std::string integration = integ[int(a.integration)];
  // Built by append: GCC 12's -Wrestrict misreads ":" + std::string&& (a false positive).
  if (a.tableSize) integration.append(":").append(std::to_string(a.tableSize));
  j["integration"] = integration;
  j["tf"] = a.tf == TransferOrder::Post ? "post" : "pre";
  j["interp"] = a.interp == Interpolation::Perspective ? "perspective" : "screen";
  const char* fb[] = {"rgba32f", "rgba16f", "rgba8"};
  j["framebuffer"] = fb[int(a.framebuffer)];
  j["opacity"] = a.opacity == OpacityModel::Exp ? "exp" : "linear";
  const char* sort[] = {"mpvonc", "centroid", "none"};
  j["sort"] = sort[int(a.sort)];
  j["point_light"] = a.pointLight == PointLight::Exact ? "exact" : "centroid";
  j["objects"] = a.objects == ObjectDepth::Exact ? "exact" : "depth_test";
  j["isosurface"] = a.isosurface == IsosurfaceMesh::Exact ? "exact" : "split";
  j["vertex_colors"] = a.quantizeVertexColors ? "uint8" : "float";
  return j;
}

}  // namespace vkvr::pt
