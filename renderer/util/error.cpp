#include "util/error.h"

namespace vkvr {
namespace {
std::string format(const std::string& file, const std::string& where, const std::string& what) {
  std::string m = file;
  for (const std::string* part : {&where, &what}) {
    if (part->empty()) continue;
    if (!m.empty()) m.append(": ");
    m.append(*part);
  }
  return m;
}
}  // namespace

InputError::InputError(std::string file, std::string where, std::string what)
    : std::runtime_error(format(file, where, what)),
      file_(std::move(file)),
      where_(std::move(where)),
      detail_(std::move(what)) {}

}  // namespace vkvr
