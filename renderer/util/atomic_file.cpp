#include "util/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <random>
#include <string>

#include "util/error.h"

namespace vkvr {
namespace {
// Path of the temporary in flight, as a fixed buffer so the signal handler can
// read it without allocating.
char gTmpPath[4096] = {0};
std::atomic<bool> gTmpActive{false};

void onInterrupt(int sig) {
  if (gTmpActive.load()) ::unlink(gTmpPath);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}
}  // namespace

void installInterruptCleanup() {
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
}

void checkWritable(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(target.string(), "", "output folder '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw InputError(target.string(), "", "output folder '" + dir.string() + "' is not writable");
  if (fs::exists(target, ec) && fs::is_directory(target, ec))
    throw InputError(target.string(), "", "output path is a folder, expected a file name");
}

void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path& tmp)>& write) {
  namespace fs = std::filesystem;
  std::random_device rd;
  fs::path tmp = target;
  tmp += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000);
  // Keep the extension last: some writers (OpenCV) pick the format from it.
  tmp += target.extension();
  std::strncpy(gTmpPath, tmp.c_str(), sizeof(gTmpPath) - 1);
  gTmpActive.store(true);
  try {
    write(tmp);
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) throw InputError(target.string(), "", "cannot rename temporary output: " + ec.message());
  } catch (...) {
    gTmpActive.store(false);
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  gTmpActive.store(false);
}

}  // namespace vkvr
