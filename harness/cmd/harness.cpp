// harness: the thin command line over the vkvr_harness library.
//   harness compare A B [--spec SPEC.json] [--json OUT.json] [--report DIR] [--max KEY=VALUE ...]
//   harness compare FOLDER_A FOLDER_B | --pairs LIST [--csv OUT.csv] [--json OUT.json] [--report DIR] ...
// Exit 0: all gates hold; 1: a --max gate is exceeded; 2: usage or input error
// (for many pairs: over all of them, docs/harness.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

#include "batch.h"
#include "comparison_run.h"
#include "gates.h"
#include "output_files.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace {

namespace fs = std::filesystem;
using namespace vkvr::harness;

struct CompareArgs {
  std::string fileA, fileB, pairsFile, specFile, jsonFile, csvFile, reportDir, cellsOut;
  std::vector<std::string> maxes;
};

void printSummary(const Comparison& c) {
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

int comparePair(const CompareArgs& args, const CompareOptions& options, const BenchmarkScene* scene,
                const std::vector<Gate>& gates) {
  if (!args.cellsOut.empty() && !scene) throw vkvr::InputError("", "--cells-out", "--spec (the cells come from its mesh)");
  if (!args.csvFile.empty()) throw vkvr::InputError("", "--csv", "a folder pair or --pairs (the summary table of many)");
  if (!args.cellsOut.empty()) vkvr::checkWritable(args.cellsOut);
  if (!args.jsonFile.empty()) vkvr::checkWritable(args.jsonFile);
  const ComparisonRun run = runComparison(loadImage(args.fileA), loadImage(args.fileB), options, scene);
  // Gates are resolved before anything is written, so a bad key writes nothing.
  const std::vector<GateResult> outcomes = evaluateGates(run.json, gates);
  if (!args.jsonFile.empty()) writeText(args.jsonFile, run.json.dump(2) + "\n");
  if (!args.reportDir.empty()) writeRunReport(args.reportDir, run);
  if (!args.cellsOut.empty())
    writeCellsVtu(args.cellsOut, scene->volumes, combinedBlobCells(*run.alignment, run.comparison));
  printSummary(run.comparison);
  if (run.alignment) std::printf("alignment (combined): %s\n", toString(run.alignment->channels[3].label));
  if (!args.reportDir.empty()) std::printf("report: %s/index.html\n", args.reportDir.c_str());
  bool exceeded = false;
  for (const GateResult& g : outcomes) {
    std::printf("gate %s = %g (max %g): %s\n", g.path.c_str(), g.value, g.limit, g.exceeded ? "EXCEEDED" : "ok");
    exceeded |= g.exceeded;
  }
  return exceeded ? vkvr::kExitThresholdExceeded : vkvr::kExitOk;
}

int compareMany(const std::vector<ImagePair>& pairs, const CompareArgs& args, const CompareOptions& options,
                const BenchmarkScene* scene, const std::vector<Gate>& gates) {
  if (!args.cellsOut.empty()) throw vkvr::InputError("", "--cells-out", "a single pair A B");
  if (!args.jsonFile.empty()) vkvr::checkWritable(args.jsonFile);
  if (!args.csvFile.empty()) vkvr::checkWritable(args.csvFile);
  BatchOptions batch;
  batch.compare = options;
  batch.scene = scene;
  batch.gates = gates;
  if (!args.reportDir.empty()) {
    batch.reportDir = args.reportDir;
    fs::create_directories(batch.reportDir);
  }
  batch.progress = [](size_t i, size_t n, const PairOutcome& o) {
    std::string what = o.error;
    if (o.status != PairStatus::Error) {
      const nlohmann::json& c = o.result["channels"]["combined"];
      what = "dominant " + c["dominant"].get<std::string>() + ", rms " + std::to_string(c["aggregate"]["rms"].get<double>());
      for (const GateResult& g : o.gates)
        if (g.exceeded) what += "; gate " + g.path + " EXCEEDED";
    }
    std::printf("[%zu/%zu] %s: %s: %s\n", i + 1, n, o.pair.name.c_str(), toString(o.status), what.c_str());
    std::fflush(stdout);
  };
  const std::vector<PairOutcome> outcomes = compareBatch(pairs, batch);
  if (!args.jsonFile.empty()) writeText(args.jsonFile, summaryJson(outcomes).dump(2) + "\n");
  if (!args.csvFile.empty()) writeText(args.csvFile, summaryCsv(outcomes));
  const int status = batchExitStatus(outcomes);
  size_t bad = 0;
  for (const PairOutcome& o : outcomes) bad += o.status != PairStatus::Ok;
  std::printf("%zu pairs, %zu not ok; exit status %d\n", outcomes.size(), bad, status);
  if (!args.reportDir.empty()) std::printf("summary: %s/index.html\n", args.reportDir.c_str());
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"harness: Williams-Uselton (1996) difference classification of volume-rendered images"};
  app.require_subcommand(1);
  CLI::App* compare = app.add_subcommand("compare", "classify diff(A, B) into noise, bias and structured difference");
  CompareArgs args;
  std::string filters;
  std::vector<double> thresholds = kDefaultBlobThresholds;
  int minBlobPixels = kDefaultMinBlobPixels;
  double tolerance = 0.0;
  compare->add_option("A", args.fileA, "image under test (EXR, PNG or TIFF), or a folder of them");
  compare->add_option("B", args.fileB, "benchmark image, or a folder with images of the same names");
  compare->add_option("--pairs", args.pairsFile, "a text file of pairs, one \"A B\" per line, instead of A and B");
  compare->add_option("--spec", args.specFile,
                      "the benchmark's generation spec: its background defines background pixels (default black); "
                      "its mesh and camera give the alignment classification (docs/alignment.md)");
  compare->add_option("--cells-out", args.cellsOut,
                      "with --spec: write the cells under the combined channel's blobs (.vtu)");
  compare->add_option("--json", args.jsonFile, "write the results as JSON here (many pairs: the summary)");
  compare->add_option("--csv", args.csvFile, "many pairs: write the summary table as CSV here");
  compare->add_option("--report", args.reportDir,
                      "write an HTML report folder here (many pairs: the summary index and one report each)");
  compare->add_option("--max", args.maxes, "gate KEY=VALUE on a JSON key (repeatable); exit 1 when exceeded");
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
    const bool listed = !args.pairsFile.empty();
    if (listed && !(args.fileA.empty() && args.fileB.empty()))
      throw vkvr::InputError("", "--pairs", "either A and B or --pairs, not both");
    if (!listed && (args.fileA.empty() || args.fileB.empty()))
      throw vkvr::InputError("", "compare", "expected A and B (two images or two folders), or --pairs LIST");
    CompareOptions options;
    if (!filters.empty()) options.cascade = parseCascade(filters);
    options.thresholds = thresholds;
    options.minBlobPixels = minBlobPixels;
    options.backgroundTolerance = tolerance;
    std::vector<Gate> gates;
    for (const std::string& m : args.maxes) gates.push_back(parseGate(m));
    std::error_code ec;
    const bool folders = !listed && fs::is_directory(args.fileA, ec) && fs::is_directory(args.fileB, ec);
    if (!listed && !folders && (fs::is_directory(args.fileA, ec) || fs::is_directory(args.fileB, ec)))
      throw vkvr::InputError(fs::is_directory(args.fileA, ec) ? args.fileB : args.fileA, "",
                             "expected a folder, since the other of A and B is one");
    const std::vector<ImagePair> pairs = listed    ? pairsFromList(args.pairsFile)
                                         : folders ? pairsFromFolders(args.fileA, args.fileB)
                                                   : std::vector<ImagePair>{};
    std::optional<BenchmarkScene> scene;
    if (!args.specFile.empty()) scene = loadBenchmarkScene(vkvr::loadSpec(args.specFile));
    const BenchmarkScene* benchmark = scene ? &*scene : nullptr;
    return listed || folders ? compareMany(pairs, args, options, benchmark, gates)
                             : comparePair(args, options, benchmark, gates);
  } catch (const vkvr::InputError& e) {
    std::fprintf(stderr, "harness: %s\n", e.what());
    return vkvr::kExitInputError;
  }
}
