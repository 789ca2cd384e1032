// The level set s = v of a volume's field as triangles, by marching
// tetrahedra: in each tet where s crosses v, the polygon (a triangle or a
// quadrilateral, split in two) through the points where s = v on its edges.
// In a linear tet s is linear, so that polygon is the level set itself and the
// surface is exact; a trilinear volume is marched over its lattice's
// conforming split into tets (mesh/tetrahedralize.h, six per cell), which
// approximates the trilinear interpolant's surface (its cubic level set) by
// the linear interpolant's on the split. For renderers that draw isosurfaces
// as geometry (the projected-tetrahedra renderer); the exact integrator finds
// them per ray instead.
#pragma once

#include "mesh/tet_mesh.h"
#include "mesh/triangle_mesh.h"

namespace vkvr {

// World-space triangles of s = value for a volume of vertex data, each wound
// so that its geometric normal points along -grad s (towards lower s: the
// normal convention of specs/README.md, "lighting"). A point where s is
// exactly the value counts as above it (symbolic perturbation: no degenerate
// triangles), and an edge's crossing is computed from its endpoints in one
// order for every tet around it, so neighbouring triangles share their
// corners exactly (the surface is watertight where the field crosses v).
// Empty where s does not cross value. Cell data are refused (InputError):
// their level sets are not surfaces of one value.
TriangleMesh marchingTetrahedra(const Volume& volume, double value);

}  // namespace vkvr
