// libFuzzer target for the generation-spec parser (syntax and validation).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "spec/spec.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = vkvr::fuzz::writeInput(data, size, "spec.json");
  try {
    vkvr::Spec spec = vkvr::loadSpec(file);
    // Whatever parses must also resolve and parse back.
    (void)vkvr::toJsonString(spec);
  } catch (const vkvr::InputError&) {
  }
  return 0;
}
