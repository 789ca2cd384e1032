// Errors that vkvr reports to its users.
//
// InputError is for anything wrong with what the user gave us (a spec, a mesh,
// an image, a command-line value): it names the file, the place inside it (a
// JSON path, a line, a byte offset) and what was expected. The CLIs turn it
// into a message on stderr and exit status 2. Programmer errors are not
// InputErrors; they are asserts.
#pragma once

#include <stdexcept>
#include <string>

namespace vkvr {

class InputError : public std::runtime_error {
 public:
  // file: the path as the user gave it (may be empty for command-line values);
  // where: "line 12", "byte 4096", "/view/eye/2", ...; what: what was wrong or expected.
  InputError(std::string file, std::string where, std::string what);

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string file_, where_, detail_;
};

// Exit codes shared by every vkvr and harness command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitThresholdExceeded = 1;  // harness --max gate failed
inline constexpr int kExitInputError = 2;         // usage or input error

}  // namespace vkvr
