// Source attribution (Williams & Uselton 1996, Section 4C: "once a structured
// object has been isolated ... the images being compared should be analyzed to
// find the source of this object"): for each blob, the cells whose projection
// covers any of its pixels, so the user can look at the culprits.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "camera/camera.h"
#include "mesh/tet_mesh.h"

namespace vkvr::harness {

struct CellRef {
  int32_t volume = 0;  // index into the spec's grids (loadVolumes order)
  int32_t tet = 0;     // tet index within that volume's mesh
  bool operator==(const CellRef&) const = default;
  auto operator<=>(const CellRef&) const = default;
};

// Tets whose projection (the convex hull of the four projected vertices)
// contains a pixel's sample point of blob k + 1 of the label image (CV_32S,
// 0 = no blob). Tets not wholly within depth [near, far] are left out (a
// perspective projection of a tet crossing the eye plane is not its
// footprint). result[k] is sorted.
std::vector<std::vector<CellRef>> attributeCells(const Camera& camera, const std::vector<Volume>& volumes,
                                                 const cv::Mat& labels, int blobCount);

// The same for several label images at once (each tet projected once):
// result[i] for images[i].
struct BlobLabels {
  cv::Mat labels;
  int blobCount = 0;
};
std::vector<std::vector<std::vector<CellRef>>> attributeCells(const Camera& camera, const std::vector<Volume>& volumes,
                                                              const std::vector<BlobLabels>& images);

// {"count": n, "ids": [...]}: ids number the tets of all grids in order (grid
// 0's tets first, then grid 1's, ...), so one integer names one cell. At most
// maxIds are listed (the smallest), with "ids_truncated": true when more
// exist, so a blob over a whole large mesh does not swell the JSON; the
// --cells-out file holds them all.
nlohmann::json cellsJson(const std::vector<CellRef>& cells, const std::vector<Volume>& volumes,
                         size_t maxIds = 1000);

}  // namespace vkvr::harness
