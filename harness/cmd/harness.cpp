// harness: the thin command line over the vkvr_harness library.
//   harness compare A B [--spec SPEC.json] [--json OUT.json] [--report DIR] [--max KEY=VALUE ...]
// Exit 0: all gates hold; 1: a --max gate is exceeded; 2: usage or input error.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "alignment_stage.h"
#include "analysis.h"
#include "gates.h"
#include "json_output.h"
#include "report.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace {

void printSummary(const vkvr::harness::Comparison& c) {
  std::printf("%s vs %s (benchmark): %dx%d, %zu non-background pixels\n", c.fileA.c_str(), c.fileB.c_str(),
              c.size.width, c.size.height, c.nonbackgroundPixels);
  std::printf("%-9s %10s %12s %12s %12s %12s  %s\n", "channel", "rms", "M_noise", "M_bias", "M_bias_all",
              "M_struc", "dominant (share)");
  for (const auto& ch : c.channels) {
    const double share = ch.verdict.dominant == "noise"  ? ch.verdict.noise
                         : ch.verdict.dominant == "bias" ? ch.verdict.bias
                                                         : ch.verdict.structured;
    std::printf("%-9s %10.5f %12.4f %12.5f %12.4f %12.4f  %s (%.2f)\n", ch.name.c_str(), ch.aggregate.rms,
                ch.M_noise, ch.bias.M_bias, ch.bias.M_bias_overall, ch.structured.M_struc,
                ch.verdict.dominant.c_str(), share);
  }
  if (!c.specDiff.differences.empty())
    std::printf("%zu parameter(s) differ between the images' specs\n", c.specDiff.differences.size());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vkvr::harness;
  CLI::App app{"harness: Williams-Uselton (1996) difference classification of volume-rendered images"};
  app.require_subcommand(1);
  CLI::App* compare = app.add_subcommand("compare", "classify diff(A, B) into noise, bias and structured difference");
  std::string fileA, fileB, specFile, jsonFile, reportDir, filters, cellsOut;
  std::vector<std::string> maxes;
  std::vector<double> thresholds = kDefaultBlobThresholds;
  int minBlobPixels = kDefaultMinBlobPixels;
  double tolerance = 0.0;
  compare->add_option("A", fileA, "image under test (EXR, PNG or TIFF)")->required();
  compare->add_option("B", fileB, "benchmark image")->required();
  compare->add_option("--spec", specFile,
                      "the benchmark's generation spec: its background defines background pixels (default black); "
                      "its mesh and camera give the alignment classification (docs/alignment.md)");
  compare->add_option("--cells-out", cellsOut, "with --spec: write the cells under the combined channel's blobs (.vtu)");
  compare->add_option("--json", jsonFile, "write the results as JSON here");
  compare->add_option("--report", reportDir, "write an HTML report folder here");
  compare->add_option("--max", maxes, "gate KEY=VALUE on a JSON key (repeatable); exit 1 when exceeded");
  compare->add_option("--filters", filters, "noise filter cascade, e.g. median:plus3,alpha0.5:plus3 (the default)");
  compare->add_option("--thresholds", thresholds, "blob thresholds on |SD|, comma separated")->delimiter(',');
  compare->add_option("--min-blob-pixels", minBlobPixels, "drop blobs smaller than this")->check(CLI::PositiveNumber);
  compare->add_option("--background-tolerance", tolerance,
                      "a pixel is background when every channel is within this of the background colour")
      ->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return vkvr::kExitInputError;
  }

  try {
    vkvr::installInterruptCleanup();
    CompareOptions options;
    if (!filters.empty()) options.cascade = parseCascade(filters);
    options.thresholds = thresholds;
    options.minBlobPixels = minBlobPixels;
    options.backgroundTolerance = tolerance;
    std::optional<vkvr::Spec> spec;
    if (!specFile.empty()) spec = vkvr::loadSpec(specFile), options.background = spec->background;
    if (!cellsOut.empty() && !spec) throw vkvr::InputError("", "--cells-out", "--spec (the cells come from its mesh)");
    if (!cellsOut.empty()) vkvr::checkWritable(cellsOut);
    std::vector<Gate> gates;
    for (const std::string& m : maxes) gates.push_back(parseGate(m));
    if (!jsonFile.empty()) vkvr::checkWritable(jsonFile);

    const LoadedImage a = loadImage(fileA), b = loadImage(fileB);
    const Comparison result = compareImages(a, b, options);
    nlohmann::json json = toJson(result);
    std::vector<vkvr::Volume> volumes;
    std::optional<ComparisonAlignment> alignment;
    std::array<std::vector<ReportPicture>, 4> pictures;
    if (spec) {
      volumes = vkvr::loadVolumes(*spec);
      alignment = alignComparison(result, *spec, volumes);
      addAlignmentJson(json, *alignment, volumes);
      pictures = alignmentPictures(*alignment, result);
    }
    // Gates are resolved before anything is written, so a bad key writes nothing.
    const std::vector<GateResult> outcomes = evaluateGates(json, gates);
    if (!jsonFile.empty())
      vkvr::writeAtomically(jsonFile, [&](const std::filesystem::path& tmp) {
        std::ofstream out(tmp);
        out << json.dump(2) << '\n';
        if (!out) throw vkvr::InputError(jsonFile, "", "cannot write JSON");
      });
    if (!reportDir.empty()) writeReport(reportDir, result, json, pictures);
    if (!cellsOut.empty()) writeCellsVtu(cellsOut, volumes, combinedBlobCells(*alignment, result));
    printSummary(result);
    if (alignment) std::printf("alignment (combined): %s\n", toString(alignment->channels[3].label));
    if (!reportDir.empty()) std::printf("report: %s/index.html\n", reportDir.c_str());
    bool exceeded = false;
    for (const GateResult& g : outcomes) {
      std::printf("gate %s = %g (max %g): %s\n", g.path.c_str(), g.value, g.limit, g.exceeded ? "EXCEEDED" : "ok");
      exceeded |= g.exceeded;
    }
    return exceeded ? vkvr::kExitThresholdExceeded : vkvr::kExitOk;
  } catch (const vkvr::InputError& e) {
    std::fprintf(stderr, "harness: %s\n", e.what());
    return vkvr::kExitInputError;
  }
}
