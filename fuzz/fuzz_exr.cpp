// libFuzzer target for the EXR reader.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "image/image.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = vkvr::fuzz::writeInput(data, size, "image.exr");
  try {
    (void)vkvr::readExr(file);
  } catch (const vkvr::InputError&) {
  }
  return 0;
}
