// The HTML report: one self-contained folder (index.html plus PNGs, no
// external resources) with A, B, the difference displays, the noise,
// noise-filtered and structured images, histograms drawn as PNG plots, blob
// overlays, the metric tables with one plain sentence per metric, and the
// parameter differences between the two images' specs.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis.h"

namespace vkvr::harness {

// A picture for a channel's structured-difference section, saved as
// <channel>_<name>.png under its caption (alignment_stage.h makes one per
// alignment class present).
struct ReportPicture {
  std::string name, caption;
  cv::Mat image;
};

// Writes the folder atomically: everything goes to a temporary folder beside
// `dir`, which then replaces `dir`. Throws InputError if it cannot be written.
// pictures: per channel (R, G, B, combined), optional.
void writeReport(const std::filesystem::path& dir, const Comparison& comparison, const nlohmann::json& json,
                 const std::array<std::vector<ReportPicture>, 4>& pictures = {});

// A histogram drawn as a bar plot (BGR, 8-bit), with an optional normal
// density of the given mean and std overlaid.
cv::Mat plotHistogram(const Histogram& h, const std::string& title, double normalMean = 0, double normalStd = 0);

}  // namespace vkvr::harness
