// What the benchmark's geometry looks like in image space: the masks against
// which structured difference is tested for alignment (Williams & Uselton
// 1996, Section 4C: "grid or cell aligned, view aligned, background aligned").
// Everything is drawn with the spec's camera at the image resolution, in
// stored-pixel coordinates: pixel (i, j) of the stored image (row 0 first, as
// the harness holds it, so image.origin = bottom_left is honoured) has its
// sample point at (i, j). Masks are CV_8U, 0 or 255.
#pragma once

#include <cstdint>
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

// A projected line piece in stored-pixel coordinates (pixel (i, j)'s sample
// point at (i, j)), oriented canonically (a.x < b.x, or a.x == b.x and a.y <=
// b.y), clipped to depth [near, far] and to a margin around the image.
struct ImageSegment {
  glm::dvec2 a, b;
};
using ImageSegments = std::vector<ImageSegment>;

// Every tet edge of every volume, once, projected. The projected-tetrahedra
// decomposition draws triangles whose edges all lie on projected tet edges
// (class 1 and class 2 alike), and the silhouette is made of them too, so all
// edges are the right set.
ImageSegments projectedEdgeSegments(const Camera& camera, const std::vector<Volume>& volumes);

// The edges (each once, projected) of the tets that hold a breakpoint: some
// corner scalar below it and some at or above it. Where the transfer function
// is linear over a tet's scalars, approximations that interpolate colours
// (tf=pre) or average the segment's ends (integration=average) are exact or
// nearly so; their error lives in these tets and bends or steps on their
// projected edges, which the full edge set dilutes with the many where SD is
// flat. Vertex data only (a cell of cell data holds one value): none else.
ImageSegments breakpointCellEdgeSegments(const Camera& camera, const std::vector<Volume>& volumes,
                                         const std::vector<double>& breakpoints);

// The edges (each once, projected) of the tets across which the transfer
// function's extinction and emission (colour times extinction, per channel)
// vary the most: the total variation of the four over the tet's scalar range
// times its longest edge, the optical depth and emission the cell could
// misplace. Most varying first, up to `samples` sample points (one per pixel
// of projected length, as the line tests take them). An approximation of the
// integral within a cell (integration=average's one homogeneous piece) is
// exact where the properties are constant across the cell and errs the more
// they vary, bending on the cell's projected edges; only tets whose projection
// is at least `minWidthPx` wide across every edge direction count, since
// kinks of edges less than a few pixels apart cannot be told apart at one
// sample per pixel. Tets not wholly within depth [near, far] are left out
// (as by cell attribution). Vertex data only (a cell of cell data holds one
// value): none else. Where `cellCentroids` is given it receives, per segment,
// the projected centroid of the tet it was taken for (the line tests' local
// null turns each tet's edges about it).
ImageSegments varyingCellEdgeSegments(const Camera& camera, const std::vector<Volume>& volumes,
                                      const TransferFunctionSpec& tf, int64_t samples, double minWidthPx,
                                      std::vector<glm::dvec2>* cellCentroids = nullptr);

// The transfer function's breakpoints: the distinct s of its points (the
// first and last too: the table is constant outside them, so they are kinks).
std::vector<double> transferBreakpoints(const TransferFunctionSpec& tf);

// Where a tet face's scalar equals a breakpoint, projected: for vertex data
// the marching-tetrahedra iso-polygon edges (each lies on a tet face; s is
// linear in a tet, so these polygons are the exact iso-surface), for cell data
// the edges of faces between cells on opposite sides.
ImageSegments isoContourSegments(const Camera& camera, const std::vector<Volume>& volumes,
                                 const std::vector<double>& breakpoints);

// The segments drawn one pixel wide (cv::line, 1/16-pixel endpoints), CV_8U.
cv::Mat drawSegments(const ImageSegments& segments, int width, int height);

// The silhouette between volume and background: pixels of the non-background
// mask with a 4-neighbour outside it (the image border is not silhouette).
cv::Mat silhouetteLines(const cv::Mat& nonBackground);

// The checkerboard's square edges: the lines between stored pixels i - 1 and i
// (x = i - 1/2; likewise rows) wherever backgroundColor changes between them
// (squares counted from the stored top-left, as camera.h does), across the
// whole image; none for a solid background.
ImageSegments checkerboardEdgeSegments(const BackgroundSpec& background, int width, int height);

// The report's picture of one alignment class: SD in grey (0 mid-grey, black
// and white at -/+ the 99th percentile of |SD| over the non-zero pixels),
// the class's geometry (`faint`, CV_8U) blended in at a quarter and where it
// explains SD (`strong`) in full `colour`. CV_8UC3 BGR.
cv::Mat overlayPicture(const cv::Mat& sd, const cv::Mat& faint, const cv::Mat& strong, const cv::Vec3b& colour);

}  // namespace vkvr::harness
