// The approximation study (issue 7): "study the changes caused by modifying
// particular parameter values" (Williams & Uselton 1996). One spec, one exact
// benchmark, and for each swept value one variant by the spec's Vulkan method
// (projected tetrahedra; the ray marcher where the spec's renderer.method is
// raymarch) that differs from the all-exact default in that one setting; each
// variant is classified against the benchmark by the harness.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "spec/spec.h"

namespace vkvr::harness {

struct Sweep {
  std::string key;                  // an approximation key of the method (integration, sort, step, ...)
  std::vector<std::string> values;  // one variant per value
};

// Parses "KEY=v1,v2,..." and checks every value as a setting of the method
// (pt or raymarch): InputError naming the argument otherwise.
Sweep parseSweep(const std::string& text, const std::string& method = "pt");

struct StudyOptions {
  std::vector<Sweep> sweeps;
  std::string device;      // Vulkan device for the PT variants
  int threads = 0;         // exact benchmark threads (0: all)
  bool progress = false;   // one line per variant on stderr
};

struct StudyRow {
  std::string key, value, label;  // label: key=value
  double frameMs = 0;             // PT frame time (classification + sort + raster + read-back)
  nlohmann::json combined;        // the harness's combined-channel results
  std::string dominant, alignment;
  std::string report;             // the variant's report folder, relative to the study folder
};

// Renders the benchmark and every variant into outDir, writes table.csv,
// table.json, plots (PNG) and index.html; returns the rows.
std::vector<StudyRow> runStudy(const std::filesystem::path& specFile, const StudyOptions& options,
                               const std::filesystem::path& outDir);

}  // namespace vkvr::harness
