// The interactive part of the report page (report_viewer.js): a container
// the script fills, and the data it reads, all inside the page:
//   vkvr-manifest: width, height, the planes (name, type, byte offset) and
//                  the overlays (name, description, colour, plane);
//   vkvr-planes:   one base64 zlib stream holding every plane: A and B (R, G,
//                  B) and per channel D, NF, X and SD as 32-bit floats stored
//                  byte plane by byte plane, the non-background mask and each
//                  overlay as bytes;
//   vkvr-result:   the comparison's JSON (blobs, labels).
// The values are exactly those the metrics were computed from.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis.h"
#include "report.h"

namespace vkvr::harness {

// RFC 4648 base64 (with padding).
std::string base64(std::string_view bytes);

// The viewer's HTML: the hidden container (shown by the script), the data
// blocks, and the script and style.
std::string viewerHtml(const Comparison& comparison, const nlohmann::json& json,
                       const std::vector<ReportOverlay>& overlays);

}  // namespace vkvr::harness
