// The alignment stage of `harness compare --spec` (docs/alignment.md): runs
// alignment.h's classification on every channel and listed blob of a
// Comparison, attributes cells to the blobs, and adds the results to the
// JSON, the report and --cells-out.
#pragma once

#include <array>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "alignment.h"
#include "analysis.h"
#include "cell_attribution.h"
#include "report.h"
#include "vtu_writer.h"

namespace vkvr::harness {

// The alignment stage of `harness compare --spec`: every channel's SD and
// every listed blob region (of every threshold level) labelled, and the cells
// under each region. Indices follow the Comparison: [channel][level][region].
struct ComparisonAlignment {
  AlignmentGeometry geometry;
  std::array<Alignment, 4> channels;
  std::array<std::vector<std::vector<Alignment>>, 4> blobs;
  std::array<std::vector<std::vector<std::vector<CellRef>>>, 4> cells;
};

// The spec's camera is used at the images' resolution (its view window kept),
// as `vkvr render --width --height` would render it.
ComparisonAlignment alignComparison(const Comparison& comparison, const Spec& spec,
                                    const std::vector<Volume>& volumes, const AlignmentOptions& options = {});

// Where channel k's grid (tf) evidence says SD kinks or steps: the upper-tail
// pieces of the line set and channel that decided it (a colour channel's for
// the combined channel where poolColourChannels took that one's).
const ImageSegments& gridEvidencePieces(const ComparisonAlignment& alignment, size_t k);
const ImageSegments& tfEvidencePieces(const ComparisonAlignment& alignment, size_t k);

// Fills channels.*.structured.alignment and each blob region's "alignment"
// label and "cells" in the JSON of json_output.h.
void addAlignmentJson(nlohmann::json& json, const ComparisonAlignment& alignment, const std::vector<Volume>& volumes);

// The combined channel's listed blobs of every level, for --cells-out.
std::vector<BlobCells> combinedBlobCells(const ComparisonAlignment& alignment, const Comparison& comparison);

// Per channel, for the report: SD with each present class's overlay (its
// geometry faint, where it explains SD in full colour), named by the class;
// with no class present, one picture of SD with the projected edges and the
// breakpoint iso-contours.
std::array<std::vector<ReportPicture>, 4> alignmentPictures(const ComparisonAlignment& alignment,
                                                            const Comparison& comparison);

}  // namespace vkvr::harness
