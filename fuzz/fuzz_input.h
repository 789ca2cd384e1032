// Shared by the libFuzzer targets: the readers take paths, so each input is
// written to a per-process file in /dev/shm (or /tmp) first. Only InputError
// is an acceptable outcome for bad bytes; any other exception escapes and
// libFuzzer reports it as a crash, as it does for sanitizer findings.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace vkvr::fuzz {

inline std::filesystem::path writeInput(const uint8_t* data, size_t size, const std::string& name) {
  std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  auto p = dir / ("vkvr-fuzz-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return p;
}

}  // namespace vkvr::fuzz
