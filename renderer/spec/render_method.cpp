#include "spec/render_method.h"

#include <algorithm>

namespace vkvr {

std::span<const RenderMethod> renderMethods() {
  static constexpr RenderMethod kMethods[] = {
      {"exact", "the exact CPU integrator (benchmark images)", false, false, true},
      {"pt",
       "Vulkan projected tetrahedra, lit by directional lights and headlights (no point lights), with opaque meshes and "
       "isosurfaces of the projected field, "
       "every approximation switched by --approx",
       true, true, false},
      {"raymarch",
       "Vulkan ray marcher for trilinear regular and rectilinear grids, with opaque meshes and isosurfaces of "
       "the marched field, every approximation switched by --approx",
       true, true, false},
  };
  return kMethods;
}

const RenderMethod* findRenderMethod(std::string_view name) {
  const auto methods = renderMethods();
  const auto it = std::find_if(methods.begin(), methods.end(), [name](const RenderMethod& m) { return m.name == name; });
  return it == methods.end() ? nullptr : &*it;
}

std::string methodNames() {
  std::string names;
  for (const RenderMethod& m : renderMethods()) names += (names.empty() ? "" : ", ") + std::string(m.name);
  return names;
}

std::string methodsWith(bool RenderMethod::*option, std::string_view prefix) {
  std::string names;
  for (const RenderMethod& m : renderMethods())
    if (m.*option) names += (names.empty() ? "" : " or ") + std::string(prefix) + std::string(m.name);
  return names;
}

}  // namespace vkvr
