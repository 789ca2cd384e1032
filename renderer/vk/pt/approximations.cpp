#include "vk/pt/approximations.h"

#include <charconv>
#include <set>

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
      {"preset", "vtk", "VTK's vtkProjectedTetrahedraMapper choices (other keys override)"},
  };
  return keys;
}

std::string approximationHelp() {
  std::string s;
  for (const auto& k : approximationKeys()) s += "  " + k.key + "=" + k.values + "\n      " + k.meaning + "\n";
  s += "  default: integration=exact,tf=post,interp=perspective,framebuffer=rgba32f,opacity=exp,sort=mpvonc\n";
  return s;
}

namespace {

[[noreturn]] void badValue(const std::string& source, const std::string& key, const std::string& value) {
  for (const auto& k : approximationKeys())
    if (k.key == key)
      throw InputError(source, key, "unknown value '" + value + "'; expected one of " + k.values);
  throw InputError(source, key, "unknown key");  // unreachable: keys are checked first
}

// "psi:64" -> 64; N must be an integer in [2, max] (psi: 4096; preint: 128,
// its N^3 table of four floats is then 32 MiB).
int tableSize(const std::string& source, const std::string& value, size_t colon, int max) {
  const std::string n = value.substr(colon + 1);
  int v = 0;
  const auto [p, ec] = std::from_chars(n.data(), n.data() + n.size(), v);
  if (ec != std::errc() || p != n.data() + n.size() || v < 2 || v > max)
    throw InputError(source, "integration",
                     "table size in '" + value + "' must be an integer from 2 to " + std::to_string(max));
  return v;
}

}  // namespace

Approximations parseApproximations(const std::map<std::string, std::string>& settings,
                                   const std::string& source) {
  std::set<std::string> known;
  for (const auto& k : approximationKeys()) known.insert(k.key);
  for (const auto& [key, value] : settings) {
    if (!known.count(key)) {
      std::string list;
      for (const auto& k : approximationKeys()) list += (list.empty() ? "" : ", ") + k.key;
      throw InputError(source, key, "unknown approximation key; valid keys: " + list);
    }
  }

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
    }
  }
  return a;
}

std::map<std::string, std::string> splitApproximationList(const std::string& list) {
  std::map<std::string, std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, end - start);
    if (!item.empty()) {
      const size_t eq = item.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError("--approx", item, "expected key=value (valid keys: " + [] {
          std::string l;
          for (const auto& k : approximationKeys()) l += (l.empty() ? "" : ", ") + k.key;
          return l;
        }() + ")");
      const std::string key = item.substr(0, eq);
      if (!out.emplace(key, item.substr(eq + 1)).second)
        throw InputError("--approx", key, "key given twice");
    }
    start = end + 1;
  }
  return out;
}

nlohmann::json toJson(const Approximations& a) {
  nlohmann::json j;
  const char* integ[] = {"exact", "psi", "preint", "average", "gouraud"};
  std::string integration = integ[int(a.integration)];
  if (a.tableSize) integration += ":" + std::to_string(a.tableSize);
  j["integration"] = integration;
  j["tf"] = a.tf == TransferOrder::Post ? "post" : "pre";
  j["interp"] = a.interp == Interpolation::Perspective ? "perspective" : "screen";
  const char* fb[] = {"rgba32f", "rgba16f", "rgba8"};
  j["framebuffer"] = fb[int(a.framebuffer)];
  j["opacity"] = a.opacity == OpacityModel::Exp ? "exp" : "linear";
  const char* sort[] = {"mpvonc", "centroid", "none"};
  j["sort"] = sort[int(a.sort)];
  j["vertex_colors"] = a.quantizeVertexColors ? "uint8" : "float";
  return j;
}

}  // namespace vkvr::pt
