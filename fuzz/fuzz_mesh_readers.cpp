// One libFuzzer target per mesh, lattice or surface reader, selected at
// compile time by VKVR_FUZZ_READER (see fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "mesh/readers.h"
#include "mesh/triangle_mesh.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vkvr;
#if defined(VKVR_FUZZ_PLOT3D_SOLUTION)
  // A fixed valid grid with a fuzzed solution file.
  const auto q = fuzz::writeInput(data, size, "solution.q");
  try {
    readPlot3d(VKVR_FUZZ_PLOT3D_SOLUTION, q, {});
  } catch (const InputError&) {
  }
#elif defined(VKVR_FUZZ_PLOT3D_GRID)
  const auto xyz = fuzz::writeInput(data, size, "grid.xyz");
  try {
    readPlot3d(xyz, {}, {});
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
