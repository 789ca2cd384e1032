// The parameter difference between two images' generation specifications
// (the EXR attributes vkvr.spec and vkvr.renderer), so that each difference
// in the pictures can be tied to the parameter that caused it.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vkvr::harness {

struct ParameterDifference {
  std::string key;  // "<attribute><JSON pointer>", e.g. "vkvr.spec/view/eye/2"
  nlohmann::json a, b;  // null where the key is absent from that image
};

struct SpecDiff {
  bool a_has_spec = false, b_has_spec = false;
  std::vector<ParameterDifference> differences;  // sorted by key
};

// Compares the leaves of the two attributes' JSON (attributes that are not
// JSON are compared as whole strings). Only attributes present in at least
// one image are looked at.
SpecDiff specDiff(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b);

}  // namespace vkvr::harness
