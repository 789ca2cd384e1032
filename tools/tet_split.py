"""vkvr's rule for splitting cells into tetrahedra, in numpy, so that VTK renders vkvr's tets.

The same rule as renderer/mesh/tetrahedralize.{h,cpp}: a cone from the
cell's vertex with the smallest global id over the faces that do not
contain it, each quad face cut along its diagonal through its smallest
global id; tets with 6|volume| <= 1e-12 h^3 (h the largest extent of the
source cell's bounding box) are dropped, negative ones reoriented. Giving
VTK these tets (instead of vtkDataSetTriangleFilter's) means both renderers
interpolate the same piecewise-linear field, so image differences come
from the renderers alone.
"""

import numpy as np

VTK_EMPTY_CELL, VTK_TETRA, VTK_VOXEL, VTK_HEXAHEDRON, VTK_WEDGE, VTK_PYRAMID = 0, 10, 11, 12, 13, 14
DEGENERATE_RELATIVE_VOLUME = 1e-12

# Faces in VTK vertex order, outward for a validly ordered cell (as tetrahedralize.cpp).
FACES = {
    VTK_TETRA: [(0, 1, 3), (1, 2, 3), (2, 0, 3), (0, 2, 1)],
    VTK_HEXAHEDRON: [(0, 4, 7, 3), (1, 2, 6, 5), (0, 1, 5, 4), (3, 7, 6, 2), (0, 3, 2, 1), (4, 5, 6, 7)],
    VTK_WEDGE: [(0, 1, 2), (3, 5, 4), (0, 3, 4, 1), (1, 4, 5, 2), (2, 5, 3, 0)],
    VTK_PYRAMID: [(0, 3, 2, 1), (0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)],
}
VERTEX_COUNT = {VTK_TETRA: 4, VTK_VOXEL: 8, VTK_HEXAHEDRON: 8, VTK_WEDGE: 6, VTK_PYRAMID: 5}


def split_cells(points, cell_type, cells):
    """Tets of cells (m x n global ids, all of cell_type) as (tets k x 4, source row k, dropped count)."""
    cells = np.asarray(cells, dtype=np.int64)
    if cell_type == VTK_VOXEL:  # voxel order is a hexahedron's with 2<->3 and 6<->7 swapped
        cells = cells[:, [0, 1, 3, 2, 4, 5, 7, 6]]
        cell_type = VTK_HEXAHEDRON
    rows = np.arange(len(cells))
    apex_local = np.argmin(cells, axis=1)
    apex = cells[rows, apex_local]
    corners = points[cells]  # m x n x 3
    h = (corners.max(axis=1) - corners.min(axis=1)).max(axis=1)
    tol = DEGENERATE_RELATIVE_VOLUME * h ** 3

    pieces, sources = [], []
    for face in FACES[cell_type]:
        face = np.array(face)
        use = ~np.isin(apex_local[:, None], face).any(axis=1)  # faces through the apex give no tet
        ids = cells[:, face]
        if len(face) == 3:
            # emit(a, b, c, apex) stores (a, c, b, apex)
            pieces.append(np.stack([ids[:, 0], ids[:, 2], ids[:, 1], apex], axis=1)[use])
            sources.append(rows[use])
        else:
            lowest = np.argmin(ids, axis=1)
            a, b, c, d = (ids[rows, (lowest + k) % 4] for k in range(4))
            pieces.append(np.stack([a, c, b, apex], axis=1)[use])
            pieces.append(np.stack([a, d, c, apex], axis=1)[use])
            sources += [rows[use], rows[use]]
    tets = np.concatenate(pieces)
    source = np.concatenate(sources)

    p = points[tets]
    vol6 = np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 3] - p[:, 0])
    keep = np.isfinite(vol6) & (np.abs(vol6) > tol[source])
    inverted = vol6 < 0
    tets[inverted] = tets[inverted][:, [0, 2, 1, 3]]
    return tets[keep], source[keep], int((~keep).sum())
