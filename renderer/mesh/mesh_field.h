// What every reader produces besides geometry: named fields on points or
// cells, and diagnostics of what it found and did.
//
// Contract for the rest of vkvr: fields may be added, never renamed.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "spec/spec.h"

namespace vkvr {

struct MeshField {
  std::string name;
  FieldLocation location = FieldLocation::Vertex;
  int components = 1;
  std::vector<double> values;  // size = components * (points or tets)
  // The type the file stores the values in ("uint8", ..., "float64";
  // mesh/sample_type.h), or "" where the reader does not say.
  std::string sampleType = {};
};

// What a reader found and did, for `vkvr info` and for honest reporting.
struct MeshDiagnostics {
  std::map<std::string, int64_t> source_cells;  // cell type name -> count as read
  int64_t degenerate_cells = 0;  // cells with zero-volume tets (relative to the cell's size); those dropped
  int64_t inverted_cells = 0;    // negative orientation; reoriented
  int64_t blanked_points = 0;    // PLOT3D iblank == 0 points
  int64_t dropped_cells = 0;     // cells not kept (blanked, degenerate)
  // Tets (after splitting) dropped for zero volume. A source cell losing some
  // but not all of its tets counts in degenerate_cells; losing all, in
  // dropped_cells too.
  int64_t degenerate_tets = 0;
  int64_t skipped_cells = 0;     // non-volume cells (triangles, lines, ...) ignored
  std::vector<std::string> notes;
};

}  // namespace vkvr
