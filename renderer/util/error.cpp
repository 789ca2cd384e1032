#include "util/error.h"

namespace vkvr {
namespace {
std::string format(const std::string& file, const std::string& where, const std::string& what) {
  std::string m;
  if (!file.empty()) m += file;
  if (!where.empty()) m += (m.empty() ? "" : ": ") + where;
  m += (m.empty() ? "" : ": ") + what;
  return m;
}
}  // namespace

InputError::InputError(std::string file, std::string where, std::string what)
    : std::runtime_error(format(file, where, what)),
      file_(std::move(file)),
      where_(std::move(where)),
      detail_(std::move(what)) {}

}  // namespace vkvr
