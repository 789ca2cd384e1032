// Where each pixel's ray enters and leaves the volumes: the reference for
// view alignment along depth (Williams & Uselton 1996, Section 4C, "view
// aligned"). A renderer that samples each ray at fixed steps from the eye or
// from a plane (a ray marcher) leaves structure that repeats with the depth
// at which its samples meet the volume's surfaces: wood grain, rings on the
// surfaces of constant depth. docs/alignment.md, "View".
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/camera.h"
#include "mesh/tet_mesh.h"

namespace vkvr::harness {

// Per stored pixel (CV_32F, NaN where the ray meets no boundary face within
// [near, far]): the depth dot(p - eye, -w) of the nearest and the farthest
// boundary point on the pixel's ray (camera.h's rays through its sample
// point), and the distance along the ray to them (from the eye in perspective;
// from the eye plane, so equal to the depth, in orthographic views).
// Boundary faces: a tet mesh's (faces of one tet only), a lattice's box.
// Beside them, where addVisibilityPeaks set them (empty otherwise), the
// depth fields of where each ray's light mostly comes from
// (visibility_peak.h).
struct BoundaryDepth {
  cv::Mat entryDepth, exitDepth, entryDistance, exitDistance;
  cv::Mat peakDepth, peakFromEntry;

  // The field by its name in DepthShellEvidence::field ("entry_depth",
  // "exit_depth", "entry_distance", "exit_distance", "peak_depth",
  // "peak_from_entry").
  const cv::Mat& field(const std::string& name) const;
  // Every field cut to box (views, not copies).
  BoundaryDepth crop(const cv::Rect& box) const;
};

BoundaryDepth boundaryDepth(const Camera& camera, const std::vector<Volume>& volumes);

}  // namespace vkvr::harness
