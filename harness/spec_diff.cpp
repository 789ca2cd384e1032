#include "spec_diff.h"

#include <set>

#include "image/image.h"

namespace vkvr::harness {

namespace {
// JSON pointer -> leaf value; a non-JSON attribute is one leaf at "".
std::map<std::string, nlohmann::json> leaves(const std::map<std::string, std::string>& attrs, const char* name) {
  std::map<std::string, nlohmann::json> out;
  const auto it = attrs.find(name);
  if (it == attrs.end()) return out;
  const nlohmann::json parsed = nlohmann::json::parse(it->second, nullptr, false);
  if (parsed.is_discarded() || !parsed.is_structured()) {
    out[""] = parsed.is_discarded() ? nlohmann::json(it->second) : parsed;
    return out;
  }
  const nlohmann::json flat = parsed.flatten();  // named: items() refers into it
  for (const auto& [k, v] : flat.items()) out[k] = v;
  return out;
}
}  // namespace

SpecDiff specDiff(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
  SpecDiff d;
  d.a_has_spec = a.count(kSpecAttribute) > 0;
  d.b_has_spec = b.count(kSpecAttribute) > 0;
  for (const char* name : {kSpecAttribute, kRendererAttribute}) {
    const auto la = leaves(a, name), lb = leaves(b, name);
    std::set<std::string> keys;
    for (const auto& [k, v] : la) keys.insert(k);
    for (const auto& [k, v] : lb) keys.insert(k);
    for (const std::string& k : keys) {
      const auto ia = la.find(k), ib = lb.find(k);
      const nlohmann::json va = ia == la.end() ? nlohmann::json() : ia->second;
      const nlohmann::json vb = ib == lb.end() ? nlohmann::json() : ib->second;
      if (va != vb) d.differences.push_back({std::string(name) + k, va, vb});
    }
  }
  return d;
}

}  // namespace vkvr::harness
