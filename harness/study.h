// The approximation study (issue 7): "study the changes caused by modifying
// particular parameter values" (Williams & Uselton 1996). One spec, one exact
// benchmark, and for each swept value one projected-tetrahedra variant that
// differs from the spec's settings (renderer.approximations; all exact when it
// has none) in that one setting; each variant is classified against the
// benchmark by the harness. Each variant's frame time is measured warm: one
// untimed frame (which pays for pipeline creation and shader compilation,
// reported as first_frame_ms), then the median of `frames` frames.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "spec/spec.h"

namespace vkvr::harness {

struct Sweep {
  std::string key;                  // a PT approximation key (integration, sort, ...)
  std::vector<std::string> values;  // one variant per value
};

// Parses "KEY=v1,v2,..." (InputError naming the argument otherwise).
Sweep parseSweep(const std::string& text);

// One PT frame of a variant, as rendered.
struct StudyFrame {
  std::string label;  // the variant's key=value
  bool timed;         // false for the first frame, which the median leaves out
  double ms;          // the whole frame (PtStats::totalMs)
};

inline constexpr int kMinStudyFrames = 3;

struct StudyOptions {
  std::vector<Sweep> sweeps;
  std::string device;      // Vulkan device for the PT variants
  int threads = 0;         // exact benchmark threads (0: all)
  int frames = kMinStudyFrames;  // timed frames per variant, after the first (>= kMinStudyFrames)
  bool progress = false;   // one line per variant on stderr
  std::function<void(const StudyFrame&)> onFrame;  // called after every PT frame, in order
};

struct StudyRow {
  std::string key, value, label;  // label: key=value
  double firstFrameMs = 0;        // the first frame: pipeline creation and shader compilation included
  double frameMs = 0;             // warm: the median of the timed frames
  nlohmann::json combined;        // the harness's combined-channel results
  std::string dominant, alignment;
  std::string report;             // the variant's report folder, relative to the study folder
};

// Renders the benchmark and every variant into outDir, writes table.csv,
// table.json, plots (PNG) and index.html; returns the rows.
std::vector<StudyRow> runStudy(const std::filesystem::path& specFile, const StudyOptions& options,
                               const std::filesystem::path& outDir);

}  // namespace vkvr::harness
