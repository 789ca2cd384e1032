// What the benchmark's geometry looks like in image space: the masks against
// which structured difference is tested for alignment (Williams & Uselton
// 1996, Section 4C: "grid or cell aligned, view aligned, background aligned").
// Everything is drawn with the spec's camera at the image resolution, in
// stored-pixel coordinates: pixel (i, j) of the stored image (row 0 first, as
// the harness holds it, so image.origin = bottom_left is honoured) has its
// sample point at (i, j). Masks are CV_8U, 0 or 255.
#pragma once

#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "camera/camera.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"

namespace vkvr::harness {

// Continuous stored-pixel coordinates of a camera.project() result: pixel
// (i, j)'s sample point maps to exactly (i, j).
glm::dvec2 storedPixel(const Camera& camera, const glm::dvec3& projected);

// Every tet edge of every volume, projected (clipped to depth [near, far]) and
// drawn one pixel wide. The projected-tetrahedra decomposition draws triangles
// whose edges all lie on projected tet edges (class 1 and class 2 alike), and
// the silhouette is made of them too, so all edges are the right set.
cv::Mat projectedEdgeLines(const Camera& camera, const std::vector<Volume>& volumes);

// The transfer function's breakpoints: the distinct s of its points (the
// first and last too: the table is constant outside them, so they are kinks).
std::vector<double> transferBreakpoints(const TransferFunctionSpec& tf);

// Where a tet face's scalar equals a breakpoint, projected: for vertex data
// the marching-tetrahedra iso-polygon edges (each lies on a tet face), for
// cell data the edges of faces between cells on opposite sides. These are the
// rays along which a pre-integration table is looked up at s_front or s_back
// equal to a breakpoint, where a coarse table misrepresents the TF's kink.
cv::Mat isoContourLines(const Camera& camera, const std::vector<Volume>& volumes,
                        const std::vector<double>& breakpoints);

// The silhouette between volume and background: pixels of the non-background
// mask with a 4-neighbour outside it (the image border is not silhouette).
cv::Mat silhouetteLines(const cv::Mat& nonBackground);

// The checkerboard's square edges: the first pixel column and row of every
// square but the leftmost/topmost (squares counted from the stored top-left,
// as camera.h's backgroundColor does); all zero for a solid background.
cv::Mat checkerboardEdgeLines(const BackgroundSpec& background, int width, int height);

// "Within about a pixel": a 3 x 3 dilation of a line mask.
cv::Mat dilateLines(const cv::Mat& lines, int radiusPx = 1);

// The report's picture: |SD| in grey (scaled to its maximum), projected mesh
// edges in green and breakpoint iso-contours in magenta, blended. CV_8UC3 BGR.
cv::Mat overlayPicture(const cv::Mat& absStructured, const cv::Mat& edgeLines,
                       const cv::Mat& isoLines);

}  // namespace vkvr::harness
