// --max KEY=VALUE gates for CI: KEY is a dotted path into the comparison JSON.
// A path that names a number at the top level ("nonbackground_pixels",
// "color.delta_e.max", "channels.R.noise.M_noise") is checked as is; any other
// path is looked up under every channel ("structured.M_struc" checks
// channels.R/G/B/combined.structured.M_struc) and must hold in each.
// A gate holds when the value is ≤ VALUE; a null value (e.g. an infinite SNR)
// never exceeds.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vkvr::harness {

struct Gate {
  std::string key;
  double limit = 0;
};

struct GateResult {
  std::string path;  // the full dotted path checked
  double value = 0, limit = 0;
  bool exceeded = false;
};

// Parses "structured.M_struc=50". Throws InputError for malformed text.
Gate parseGate(const std::string& text);

// Throws InputError when a key resolves to no number anywhere.
std::vector<GateResult> evaluateGates(const nlohmann::json& result, const std::vector<Gate>& gates);

}  // namespace vkvr::harness
