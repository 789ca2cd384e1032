#include "gates.h"

#include <sstream>

#include "util/error.h"

namespace vkvr::harness {

namespace {
const nlohmann::json* lookup(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* cur = &j;
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (!cur->is_object() || !cur->contains(part)) return nullptr;
    cur = &(*cur)[part];
  }
  return cur;
}
}  // namespace

Gate parseGate(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("", "--max '" + text + "'", "expected KEY=VALUE, e.g. structured.M_struc=50");
  Gate g;
  g.key = text.substr(0, eq);
  size_t used = 0;
  try {
    g.limit = std::stod(text.substr(eq + 1), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || eq + 1 + used != text.size())
    throw InputError("", "--max '" + text + "'", "the limit is not a number");
  return g;
}

std::vector<GateResult> evaluateGates(const nlohmann::json& result, const std::vector<Gate>& gates) {
  std::vector<GateResult> out;
  for (const Gate& g : gates) {
    std::vector<std::string> paths;
    if (const auto* v = lookup(result, g.key); v && (v->is_number() || v->is_null())) {
      paths.push_back(g.key);
    } else {
      for (const char* ch : {"R", "G", "B", "combined"}) {
        const std::string p = std::string("channels.") + ch + "." + g.key;
        if (const auto* w = lookup(result, p); w && (w->is_number() || w->is_null())) paths.push_back(p);
      }
    }
    if (paths.empty())
      throw InputError("", "--max " + g.key, "no numeric key of that name in the comparison (see docs/harness.md)");
    for (const std::string& p : paths) {
      const nlohmann::json& v = *lookup(result, p);
      GateResult r{p, v.is_number() ? v.get<double>() : 0.0, g.limit, false};
      r.exceeded = v.is_number() && r.value > g.limit;
      out.push_back(r);
    }
  }
  return out;
}

}  // namespace vkvr::harness
