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
                        {0, 220, 0}, run.alignment->geometry.edgeLines});
    const cv::Size size = run.comparison.size;
    overlays.push_back({"breakpoint contours",
                        "Where a tetrahedron face's scalar equals a transfer-function breakpoint, projected.",
                        {235, 0, 235}, drawSegments(run.alignment->geometry.isoContours, size.width, size.height)});
    // Where the combined channel's SD kinks or steps on them (the line
    // pieces in the upper tail of the sparse test), for a present class.
    const Alignment& combined = run.alignment->channels[3];
    if (combined.grid.present)
      overlays.push_back({"grid evidence",
                          "The projected edges along which the combined channel's SD kinks or steps (grid present).",
                          {120, 255, 120}, drawSegments(gridEvidencePieces(*run.alignment, 3), size.width, size.height)});
    if (combined.tf.present)
      overlays.push_back({"tf evidence",
                          "The breakpoint contours along which the combined channel's SD kinks or steps (tf present).",
                          {255, 140, 255}, drawSegments(tfEvidencePieces(*run.alignment, 3), size.width, size.height)});
  }
  return overlays;
}

void writeRunReport(const std::filesystem::path& dir, const ComparisonRun& run) {
  writeReport(dir, run.comparison, run.json,
              run.alignment ? alignmentPictures(*run.alignment, run.comparison)
                            : std::array<std::vector<ReportPicture>, 4>{},
              reportOverlays(run));
}

}  // namespace vkvr::harness
