// Where each pixel's light mostly comes from: the depth at which the
// benchmark ray's extinction times its transmittance, tau(t) T(t), peaks.
// A ray marcher's fixed steps sample a thin, dense feature (a shell of high
// extinction) a number of times that depends on where the feature lies
// between two samples, so its wood grain follows that feature's depth, not
// the volume's boundary: from the view planes when the samples lie on planes
// of constant depth, from the entry point when they start there (Williams &
// Uselton 1996, Section 4C, "view aligned"; docs/alignment.md, "View").
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "boundary_depth.h"
#include "camera/camera.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"

namespace vkvr::harness {

// Where volumes are one trilinear lattice under a transfer function with
// some extinction, sets depth.peakDepth (the depth dot(p - eye, -w) of the
// peak) and depth.peakFromEntry (its distance along the ray past
// depth.entryDistance), NaN where a ray has no peak inside the lattice (one
// at its first or last sample is the boundary's); otherwise leaves them
// empty: tet meshes (their renderers here do not step), and several volumes
// (mirror images, more grids), whose transmittance along a ray would need
// their segments merged in ray order. Opaque objects are not seen. The peak
// is searched at eight points per cell crossed, refined by a parabola
// through its neighbours; in a cell whose largest extinction cannot beat the
// peak found so far the points only add optical depth: a reference for
// phases of a step of a voxel or more, not a render.
void addVisibilityPeaks(BoundaryDepth& depth, const Camera& camera, const std::vector<Volume>& volumes,
                        const TransferFunctionSpec& transferFunction);

}  // namespace vkvr::harness
