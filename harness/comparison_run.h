// One `harness compare` of an image under test against a benchmark, as the
// CLI, the study and the Python package run it: the classification
// (analysis.h), its JSON (json_output.h) and, given the benchmark's spec, the
// alignment stage (alignment_stage.h) with its JSON, so that every front end
// reports the same numbers.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "alignment_stage.h"
#include "analysis.h"
#include "mesh/tet_mesh.h"
#include "report.h"
#include "spec/spec.h"

namespace vkvr::harness {

// The benchmark's spec and its meshes, read once for any number of comparisons.
struct BenchmarkScene {
  Spec spec;
  std::vector<Volume> volumes;
};
BenchmarkScene loadBenchmarkScene(const Spec& spec);

struct ComparisonRun {
  Comparison comparison;
  nlohmann::json json;                           // toJson(comparison) plus the alignment results
  std::optional<ComparisonAlignment> alignment;  // with a scene only
};

// With a scene, its background defines the background pixels (it replaces
// options.background) and the alignment stage runs on its meshes and camera.
ComparisonRun runComparison(const LoadedImage& a, const LoadedImage& b, CompareOptions options,
                            const BenchmarkScene* scene);

// The overlays the interactive report offers for a run: the silhouette always,
// the projected mesh edges and breakpoint contours with a scene.
std::vector<ReportOverlay> reportOverlays(const ComparisonRun& run);

// writeReport with the run's JSON, alignment pictures and overlays.
void writeRunReport(const std::filesystem::path& dir, const ComparisonRun& run);

}  // namespace vkvr::harness
