// The HTML report: one self-contained page (index.html, every picture and
// datum embedded, nothing fetched) beside result.json. With JavaScript it
// opens with an interactive viewer (report_viewer.h): A/B flip and side by
// side, a magnifier over A, B, D, NF, X and SD in step, the raw float values
// under the pointer, exposure, colour maps for signed differences,
// histograms of a drawn rectangle, toggled overlays and the blobs. Below it,
// for every reader, the static pictures: A, B, the difference displays, the
// noise, noise-filtered and structured images, histograms drawn as PNG plots,
// blob overlays, the metric tables with one plain sentence per metric, and
// the parameter differences between the two images' specs.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis.h"

namespace vkvr::harness {

// A named line picture the reader lays over every view of the interactive
// report with a toggle (alignment features: mesh edges, breakpoint contours,
// the silhouette, ...). The report shows whatever list it is given.
struct ReportOverlay {
  std::string name;         // beside its toggle, e.g. "mesh edges"
  std::string description;  // one sentence: what the lines are
  cv::Vec3b rgb;            // its colour
  cv::Mat lines;            // CV_8U, the images' size, non-zero on the overlay
};

// Writes the folder atomically: everything goes to a temporary folder beside
// `dir`, which then replaces `dir`. Throws InputError if it cannot be written.
// alignmentOverlays (per channel, optional): the static |SD| pictures with the
// projected mesh edges and breakpoint contours (alignment_stage.h).
void writeReport(const std::filesystem::path& dir, const Comparison& comparison, const nlohmann::json& json,
                 const std::array<cv::Mat, 4>& alignmentOverlays = {},
                 const std::vector<ReportOverlay>& overlays = {});

// A histogram drawn as a bar plot (BGR, 8-bit), with an optional normal
// density of the given mean and std overlaid.
cv::Mat plotHistogram(const Histogram& h, const std::string& title, double normalMean = 0, double normalStd = 0);

}  // namespace vkvr::harness
