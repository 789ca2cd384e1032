// One libFuzzer target per mesh reader, selected at compile time by
// VKVR_FUZZ_READER (see fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "mesh/readers.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vkvr;
#if defined(VKVR_FUZZ_PLOT3D)
  // The first half of the input is the grid file, the rest the solution.
  const size_t half = size / 2;
  const auto xyz = fuzz::writeInput(data, half, "grid.xyz");
  const auto q = fuzz::writeInput(data + half, size - half, "solution.q");
  try {
    readPlot3d(xyz, q, {});
  } catch (const InputError&) {
  }
#else
  const auto file = fuzz::writeInput(data, size, "input." VKVR_FUZZ_EXT);
  try {
    VKVR_FUZZ_READER(file);
  } catch (const InputError&) {
  }
#endif
  return 0;
}
