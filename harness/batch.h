// `harness compare` over many pairs, as idiff users run it over a test suite:
// a folder pair (the same file names in both) or a list of pairs, one
// comparison and report each, and one summary table (CSV, JSON, HTML index)
// with an exit status over all of them.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "comparison_run.h"
#include "gates.h"

namespace vkvr::harness {

struct ImagePair {
  std::string name;  // the file name (folders) or the list's A path as written
  std::filesystem::path a, b;
  std::string error;  // set when the pair cannot be formed (e.g. no counterpart)
};

// Every image file (.exr, .png, .tif, .tiff) of either folder, by name, in
// name order; a name found in one folder only is a pair with its error set.
// Throws InputError when a folder is missing or holds no images.
std::vector<ImagePair> pairsFromFolders(const std::filesystem::path& folderA, const std::filesystem::path& folderB);

// A text file of pairs, one per line: "A B" (separated by whitespace or a
// tab; '#' starts a comment; blank lines are skipped); relative paths are
// relative to the list's folder. Throws InputError naming the line of a
// malformed entry or an empty list.
std::vector<ImagePair> pairsFromList(const std::filesystem::path& listFile);

enum class PairStatus { Ok, Exceeded, Error };
const char* toString(PairStatus status);

struct PairOutcome {
  ImagePair pair;
  PairStatus status = PairStatus::Ok;
  std::string error;            // Error: what went wrong
  nlohmann::json result;        // the comparison's JSON (null on error)
  std::vector<GateResult> gates;
  std::string report;           // the pair's report, relative to the summary folder ("" without one)
};

struct BatchOptions {
  CompareOptions compare;
  const BenchmarkScene* scene = nullptr;  // one benchmark spec for every pair
  std::vector<Gate> gates;
  std::filesystem::path reportDir;        // "": no reports, no summary folder
  std::function<void(size_t index, size_t total, const PairOutcome&)> progress;
};

// Compares every pair. A pair that cannot be read or compared becomes an
// Error outcome and the others go on; a gate naming no number is a usage
// error (InputError) found on the first pair compared. With a reportDir,
// each pair's report goes to reportDir/pairs/NNN_name/ and the summary
// (index.html, summary.csv, summary.json) to reportDir.
std::vector<PairOutcome> compareBatch(const std::vector<ImagePair>& pairs, const BatchOptions& options);

// The summary: per pair its status, the combined channel's headline
// metrics, the exceeded gates and the full result; the counts and the exit
// status over all.
nlohmann::json summaryJson(const std::vector<PairOutcome>& outcomes);
std::string summaryCsv(const std::vector<PairOutcome>& outcomes);
std::string summaryHtml(const std::vector<PairOutcome>& outcomes);

// kExitInputError when any pair is an error, else kExitThresholdExceeded
// when any gate is exceeded, else kExitOk.
int batchExitStatus(const std::vector<PairOutcome>& outcomes);

}  // namespace vkvr::harness
