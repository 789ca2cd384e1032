// The approximation study (issue 7): "study the changes caused by modifying
// particular parameter values" (Williams & Uselton 1996). One spec, one exact
// benchmark, and for each swept value one variant by the spec's Vulkan method
// (projected tetrahedra; the ray marcher where the spec's renderer.method is
// raymarch) that differs from the spec's settings (renderer.approximations; all exact when it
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
  std::string key;                  // an approximation key of the method (integration, sort, step, ...)
  std::vector<std::string> values;  // one variant per value
};

// Parses "KEY=v1,v2,..." and checks every value as a setting of the method
// (pt or raymarch): InputError naming the argument otherwise.
Sweep parseSweep(const std::string& text, const std::string& method = "pt");

// One frame of a variant, as rendered.
struct StudyFrame {
  std::string label;  // the variant's key=value
  bool timed;         // false for the first frame, which the median leaves out
  double ms;          // the whole frame (PtStats::totalMs, RaymarchStats::totalMs)
};

inline constexpr int kMinStudyFrames = 3;

struct StudyOptions {
  std::vector<Sweep> sweeps;
  std::string device;      // Vulkan device for the PT variants
  int threads = 0;         // exact benchmark threads (0: all)
  int frames = kMinStudyFrames;  // timed frames per variant, after the first (>= kMinStudyFrames)
  bool progress = false;   // one line per variant on stderr
  std::function<void(const StudyFrame&)> onFrame;  // called after every variant frame, in order
};

struct StudyRow {
  std::string key, value, label;  // label: key=value
  double firstFrameMs = 0;        // the first frame: pipeline creation and shader compilation included
  double frameMs = 0;             // warm: the median of the timed frames
  double renderMs = 0;            // every frame of the variant, wall, the first included
  double compareMs = 0;           // the harness's comparison with the benchmark, alignment stage included
  double outputMs = 0;            // writing the variant's image, preview, report and JSON
  nlohmann::json combined;        // the harness's combined-channel results
  std::string dominant, alignment;
  std::string report;             // the variant's report folder, relative to the study folder
};

// Renders the benchmark and every variant into outDir, writes table.csv,
// table.json, plots (PNG) and index.html; returns the rows.
std::vector<StudyRow> runStudy(const std::filesystem::path& specFile, const StudyOptions& options,
                               const std::filesystem::path& outDir);

}  // namespace vkvr::harness
