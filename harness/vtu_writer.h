// --cells-out FILE.vtu: the cells attributed to each blob, as a VTK XML
// UnstructuredGrid (ascii) that ParaView opens, so the user can look at the
// cells behind a structured difference. One VTK_TETRA per (blob, cell) pair,
// so thresholding on "blob" shows each blob's cells whole even where blobs
// share cells. Cell data: blob (its number), threshold (the |SD| level it
// was found at), cell_id (the id of cellsJson), volume (grid index), tet
// (index within the grid), and the scalar when it lives on cells; point
// data: the scalar when it lives on vertices. Written atomically
// (renderer/util/atomic_file.h).
#pragma once

#include <filesystem>
#include <vector>

#include "cell_attribution.h"
#include "mesh/tet_mesh.h"

namespace vkvr::harness {

struct BlobCells {
  int blob = 0;
  double threshold = 0.0;
  std::vector<CellRef> cells;  // attributeCells' result for this blob
};

void writeCellsVtu(const std::filesystem::path& file, const std::vector<Volume>& volumes,
                   const std::vector<BlobCells>& blobs);

}  // namespace vkvr::harness
