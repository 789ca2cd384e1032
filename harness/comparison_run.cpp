#include "comparison_run.h"

#include "json_output.h"
#include "mesh_overlay.h"

namespace vkvr::harness {

BenchmarkScene loadBenchmarkScene(const Spec& spec) { return {spec, loadVolumes(spec)}; }

ComparisonRun runComparison(const LoadedImage& a, const LoadedImage& b, CompareOptions options,
                            const BenchmarkScene* scene) {
  if (scene) options.background = scene->spec.background;
  ComparisonRun run;
  run.comparison = compareImages(a, b, options);
  run.json = toJson(run.comparison);
  if (scene) {
    run.alignment = alignComparison(run.comparison, scene->spec, scene->volumes);
    addAlignmentJson(run.json, *run.alignment, scene->volumes);
  }
  return run;
}

std::vector<ReportOverlay> reportOverlays(const ComparisonRun& run) {
  std::vector<ReportOverlay> overlays = {
      {"silhouette", "The border between volume and background: non-background pixels with a 4-neighbour outside.",
       {255, 190, 0}, silhouetteLines(run.comparison.mask)}};
  if (run.alignment) {
    overlays.push_back({"mesh edges", "Every tetrahedron edge of the benchmark's meshes, projected with its camera.",
                        {0, 220, 0}, run.alignment->masks.edgeLines});
    overlays.push_back({"breakpoint contours",
                        "Where a tetrahedron face's scalar equals a transfer-function breakpoint, projected.",
                        {235, 0, 235}, run.alignment->masks.isoLines});
  }
  return overlays;
}

void writeRunReport(const std::filesystem::path& dir, const ComparisonRun& run) {
  writeReport(dir, run.comparison, run.json,
              run.alignment ? alignmentOverlays(*run.alignment, run.comparison) : std::array<cv::Mat, 4>{},
              reportOverlays(run));
}

}  // namespace vkvr::harness
