// What the Vulkan renderers' approximation settings (`--approx key=value,...`,
// spec.renderer.approximations) share: the key list each renderer declares
// (for --help and error messages), the check that every key is known, and
// the splitting of a command-line list. Each renderer parses the values of
// its own keys (vk/pt/approximations.h, vk/raymarch/approximations.h).
#pragma once

#include <map>
#include <span>
#include <string>

namespace vkvr::gpu {

// One key and the values it accepts.
struct ApproximationKey {
  std::string key;
  std::string values;  // e.g. "exact|psi:N|preint:N|average|gouraud"
  std::string meaning;
};

// One line per key (two: key=values, then its meaning), then the defaults.
std::string approximationHelp(std::span<const ApproximationKey> keys, const std::string& defaults);

// "a, b, c": the keys, for messages.
std::string keyList(std::span<const ApproximationKey> keys);

// Throws InputError (file = source, where = the key) for a key not in keys,
// naming the valid ones.
void checkKeys(const std::map<std::string, std::string>& settings, std::span<const ApproximationKey> keys,
               const std::string& source);

// Throws InputError naming the values the key accepts.
[[noreturn]] void badValue(std::span<const ApproximationKey> keys, const std::string& source, const std::string& key,
                           const std::string& value);

// The integer spelled by `digits` (all of it), a part of `value`, the setting
// of `key`: InputError unless it lies in [min, max]. what names it ("table
// size", "tile size").
int integerSetting(const std::string& source, const std::string& key, const std::string& value,
                   const std::string& digits, int min, int max, const std::string& what);

// Splits "k=v,k2=v2" into a map (InputError naming the valid keys for an item
// without '=', and for a repeated key).
std::map<std::string, std::string> splitApproximationList(const std::string& list, std::span<const ApproximationKey> keys);

}  // namespace vkvr::gpu
