#include "vk/approximation_keys.h"

#include <algorithm>
#include <charconv>

#include "util/error.h"

namespace vkvr::gpu {

std::string approximationHelp(std::span<const ApproximationKey> keys, const std::string& defaults) {
  std::string s;
  for (const auto& k : keys) s += "  " + k.key + "=" + k.values + "\n      " + k.meaning + "\n";
  return s + "  default: " + defaults + "\n";
}

std::string keyList(std::span<const ApproximationKey> keys) {
  std::string list;
  for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k.key;
  return list;
}

void checkKeys(const std::map<std::string, std::string>& settings, std::span<const ApproximationKey> keys,
               const std::string& source) {
  for (const auto& entry : settings)
    if (std::none_of(keys.begin(), keys.end(), [&](const ApproximationKey& k) { return k.key == entry.first; }))
      throw InputError(source, entry.first, "unknown approximation key; valid keys: " + keyList(keys));
}

void badValue(std::span<const ApproximationKey> keys, const std::string& source, const std::string& key,
              const std::string& value) {
  for (const auto& k : keys)
    if (k.key == key) throw InputError(source, key, "unknown value '" + value + "'; expected one of " + k.values);
  throw InputError(source, key, "unknown approximation key; valid keys: " + keyList(keys));
}

int integerSetting(const std::string& source, const std::string& key, const std::string& value,
                   const std::string& digits, int min, int max, const std::string& what) {
  int v = 0;
  const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (digits.empty() || ec != std::errc() || p != digits.data() + digits.size() || v < min || v > max)
    throw InputError(source, key,
                     what + " in '" + value + "' must be an integer from " + std::to_string(min) + " to " +
                         std::to_string(max));
  return v;
}

std::map<std::string, std::string> splitApproximationList(const std::string& list, std::span<const ApproximationKey> keys) {
  std::map<std::string, std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, end - start);
    if (!item.empty()) {
      const size_t eq = item.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError("--approx", item, "expected key=value (valid keys: " + keyList(keys) + ")");
      const std::string key = item.substr(0, eq);
      if (!out.emplace(key, item.substr(eq + 1)).second) throw InputError("--approx", key, "key given twice");
    }
    start = end + 1;
  }
  return out;
}

}  // namespace vkvr::gpu
