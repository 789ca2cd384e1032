// Rendering a generation spec with a named method: the one place that picks
// the renderer, shared by `vkvr render` and the Python package's
// vkvr.render(). A request may override the spec's method, approximation
// settings and image size; the resolved spec (with those overrides) is what
// the image's kSpecAttribute records.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "image/image.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"

namespace vkvr {

struct RenderRequest {
  std::string method;                                // "" keeps the spec's renderer.method
  std::map<std::string, std::string> approximations; // override the spec's settings key by key
  std::optional<int> width, height;                  // override image.width / image.height
  std::string device;                                // Vulkan device ("" = first usable)
  std::optional<int> threads;                        // CPU worker threads (unset = all cores)
  bool progress = false;                             // exact: a progress bar on stderr
  bool verbose = false;                              // RenderResult::details: start-up parts, first and steady frame
  // How the caller spells each option, for messages ("--approx" on the
  // command line, "approx" in Python).
  struct Names {
    std::string method = "--method", approximations = "--approx", device = "--device", threads = "--threads";
  } names;
};

// The spec as the request renders it: size, method and approximation
// overrides applied and checked (InputError naming the request's part or the
// spec) before any mesh is read. An option the chosen method would not read
// (spec/render_method.h) is an InputError naming both and what to use instead,
// never ignored.
Spec resolveRenderSpec(Spec spec, const RenderRequest& request);

struct RenderResult {
  ImageRGBA image;
  nlohmann::json renderer;  // the vkvr.renderer header: method and settings (never the thread count)
  std::string summary;      // one line for a terminal
  std::string details;      // request.verbose: the start-up parts, the first frame and the steady state
};

// Renders a resolved spec (resolveRenderSpec) with spec.renderer.method.
// Throws InputError for an unknown method or what the method cannot draw.
RenderResult renderSpec(const Spec& spec, const std::vector<Volume>& volumes, const RenderRequest& request);


// The string header attributes every image vkvr renders carries.
std::map<std::string, std::string> renderAttributes(const Spec& spec, const RenderResult& result);

}  // namespace vkvr
