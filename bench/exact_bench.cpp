// Exact integrator benchmark: seconds and Mrays/s for a spec at a given size,
// and peak memory. One JSON line per timed render; the mesh is loaded once
// (not timed); each render's time covers building the boundary-face grid
// (tets) or marking the clear cells (lattices), walking, integrating and
// compositing (all threads), not file writing.
//
//   exact_bench SPEC [--size N] [--repeat R] [--threads T]
//
// bench/vtk_peer.py --method exact alternates it with VTK's ray-cast mapper.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "exact/exact_integrator.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"
#include "util/error.h"

int main(int argc, char** argv) {
  using namespace vkvr;
  if (argc < 2) {
    std::fprintf(stderr, "usage: exact_bench SPEC [--size N] [--repeat R] [--threads T]\n");
    return 2;
  }
  int size = 0, repeat = 3, threads = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const int value = std::atoi(argv[i + 1]);
    if (key == "--size") size = value;
    else if (key == "--repeat") repeat = value;
    else if (key == "--threads") threads = value;
    else {
      std::fprintf(stderr, "exact_bench: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  try {
    Spec spec = loadSpec(argv[1]);
    if (size > 0) spec.image.width = spec.image.height = size;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<Volume> volumes = loadVolumes(spec);
    const double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    size_t tets = 0, cells = 0;  // tets of linear grids, cells of trilinear lattices
    for (const Volume& v : volumes) (v.trilinear() ? cells : tets) += size_t(v.cellCount());
    ExactOptions options;
    options.threads = threads;
    auto cpuSeconds = [] {
      rusage u{};
      getrusage(RUSAGE_SELF, &u);
      return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
    };
    for (int r = 0; r < repeat; ++r) {
      ExactStats stats;
      const double cpu0 = cpuSeconds();
      renderExact(spec, volumes, options, &stats);
      const double cpu = cpuSeconds() - cpu0;
      rusage usage{};
      getrusage(RUSAGE_SELF, &usage);
      std::printf(
          "{\"spec\": \"%s\", \"width\": %d, \"height\": %d, \"tets\": %zu, \"cells\": %zu, \"threads\": %d, "
          "\"load_seconds\": %.3f, \"seconds\": %.4f, \"cpu_seconds\": %.4f, \"mrays_per_s\": %.4f, \"tet_steps\": %lld, "
          "\"lattice_cells\": %lld, \"clear_cells\": %lld, \"clear_bricks\": %lld, \"peak_rss_mb\": %.1f}\n",
          argv[1], spec.image.width, spec.image.height, tets, cells, threads, loadSeconds, stats.seconds, cpu,
          double(stats.rays) / stats.seconds * 1e-6, static_cast<long long>(stats.steps),
          static_cast<long long>(stats.latticeCells), static_cast<long long>(stats.clearCells),
          static_cast<long long>(stats.clearBricks),
          usage.ru_maxrss / 1024.0);
      std::fflush(stdout);
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "exact_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
