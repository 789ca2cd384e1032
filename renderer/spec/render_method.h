// The rendering methods a spec may name (renderer.method, vkvr render
// --method) and which options each takes. One entry per method: the spec
// parser and the CLIs read this table to refuse an option that does not apply
// to the chosen method, naming both, instead of ignoring it
// (docs/reliability.md, "Nothing is silently ignored").
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace vkvr {

struct RenderMethod {
  std::string_view name;        // as renderer.method and --method spell it
  std::string_view what;        // one line, for --help
  bool approximations = false;  // takes renderer.approximations and --approx
  bool device = false;          // runs on a Vulkan device: --device picks it
  bool threads = false;         // its work is split over --threads CPU threads
};

std::span<const RenderMethod> renderMethods();
// The method of that name, or nullptr.
const RenderMethod* findRenderMethod(std::string_view name);
// Every method's name, joined by ", " (for messages).
std::string methodNames();
// The names of the methods for which `option` is true, each after `prefix`,
// joined by " or " (e.g. "--method pt"): what to use instead.
std::string methodsWith(bool RenderMethod::*option, std::string_view prefix = "");

}  // namespace vkvr
