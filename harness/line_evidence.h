// Whether a structured-difference image SD steps or kinks *across* a given set
// of projected lines (tet edges, breakpoint iso-contours, checkerboard square
// edges), judged from the lines' own directions and sub-pixel positions: the
// kink and step of SD measured on each line and averaged along it, against
// the same measured on the line moved 3 and 4 pixels to either side along its
// own normal. Structure that merely lies *near* the lines (a band, a blob, a
// smooth gradient, other lines' structure) shows the same on and beside them,
// however densely the lines cover the picture; structure *on* them peaks at
// offset 0 (docs/alignment.md, "Line evidence").
#pragma once

#include <array>
#include <concepts>
#include <vector>

#include <opencv2/core.hpp>

#include "mesh_overlay.h"

namespace vkvr::harness {

// At a point p on a line with unit normal n, with f(t) = SD(p + t n) read
// bilinearly, the line's kink and step at offset d along n are
//   kink(d) = f(d+1)/2 + f(d-1)/2 - 2 f(d) + f(d+2) + f(d-2) - f(d+3)/2 - f(d-3)/2
//   step(d) = 3/2 (f(d+1) - f(d-1)) - (f(d+3) - f(d-3))/2:
// the slope change across d less the curvature beside it, and the jump
// across d less the gradient beside it. Each is blind to constants, gradients
// and curvature (1, t, t^2), kink to a step and step to a kink; kink = a
// for a max(t - d, 0), step = b for b H(t - d) (H(0) = 1/2). kink is the
// least-squares hinge coefficient of a fit of 1, t, t^2, hinge and step to
// the seven reads.
// Inline: the rows-and-columns test takes them at every pixel.
template <class T>
  requires std::same_as<T, float> || std::same_as<T, double>
inline double kinkAcross(const T* f) {  // f[-3..3] around the offset
  return 0.5 * (double(f[1]) + f[-1]) - 2.0 * f[0] + f[2] + f[-2] - 0.5 * (double(f[3]) + f[-3]);
}
template <class T>
  requires std::same_as<T, float> || std::same_as<T, double>
inline double stepAcross(const T* f) {
  return 1.5 * (double(f[1]) - f[-1]) - 0.5 * (double(f[3]) - f[-3]);
}

// The offsets beside a line against which the line itself is compared.
inline constexpr std::array<int, 4> kBesideOffsetsPx = {-4, -3, 3, 4};

// Lines are measured in pieces of up to 16 sample points (one per pixel of
// length). A piece's coherent energy at offset d is E(d) = n mean(measure(d))^2
// over its n sample points: noise along the line averages out of the mean,
// structure that follows the line does not. Pieces whose midpoints share a
// 4 x 4 pixel cell and whose lines' directions share a 15 degree bin are one
// unit (collinear stacks of projected edges read the same pixels). Two tests
// of "SD ignores the lines", each standard normal under it:
//   z (diffuse): sum over units of x = E(0) - mean_beside E(d), over
//     sqrt(sum x^2): the score test, for many lines a little;
//   sparseZ: with one beside offset b per unit (the same for its pieces, so
//     that E(0) and E(b) are exchangeable under the hypothesis), among the
//     units whose larger of the two is above the median, (N+ - N-) /
//     sqrt(N+ + N-), N+ counting E(0) > 4 E(b) and N- E(b) > 4 E(0): the
//     sign test on the tails, for a few lines a lot.
// contrast = sum E(0) / sum mean_beside E(d) - 1. Calibrated against the same
// lines moved by large rigid motions over real renders' SD and against noise
// (alignment_test, docs/alignment.md).
// motionZ (magnitude, for few lines: the two tests above cannot exceed about
//   sqrt(units)): the units' on-line energy beyond the beside mean, per
//   sample point, against the same for the lines moved by 32 rigid motions
//   (turns of 5-20 degrees about the image centre, shifts of 3-15 px), as a t
//   of that null's mean and spread (31 degrees of freedom) turned into a
//   normal deviate; only where the lines have at most motionSamples sample
//   points, else 0.
struct ProfileContrast {
  double contrast = 0.0, z = 0.0, sparseZ = 0.0, motionZ = 0.0;
};

struct LineEvidence {
  ProfileContrast kink, step;
  int lines = 0;        // lines measured
  int64_t samples = 0;  // their sample points
  // The |SD| the lines account for: over the units where SD kinks or steps
  // on the lines (either measure's sign-test upper tail), SD's departure from
  // a straight line across the 7 px band along them (|f - (mean + slope t)|
  // summed over the reads t = -3..3 and the sample points), less the same at
  // the unit's beside offset (what is there anyway), per copy of a line;
  // less the same with on and beside swapped over the lower tail (what
  // selecting units by a tail yields by chance), so 0 on average when SD
  // ignores the lines.
  double explained = 0.0;
  // The pieces of the units where SD kinks or steps on the lines (the sign
  // test's upper tail of either measure), for pictures.
  ImageSegments plus;
};

struct LineEvidenceOptions {
  int minSamples = 3;  // sample points for a piece to count
  // Kinks and steps below this fraction of RMS(SD) over the counted pixels
  // are not structure: a unit whose larger energy is below n (floor RMS)^2
  // takes no part in either test. Keeps a smooth SD (a blob, whose kinks are
  // tiny but not 0: the operators are blind to t^2, not to t^4) from scoring.
  double floor = 3e-2;
  // Beyond this many sample points in all (a mesh whose projected edges lie
  // many to a pixel) one line in k is measured, chosen pseudo-randomly, k the
  // smallest that keeps within it.
  int64_t maxSamples = 1000000;
  int64_t motionSamples = 60000;  // the most sample points for the motion test
};

// SD of every channel (CV_32F each, one size) along every line. A sample point
// counts when it lies in `counted` and all its reads (offsets -7..7 px along
// the normal) have their four pixels in `readable` (both CV_8U).
std::vector<LineEvidence> lineEvidence(const std::vector<cv::Mat>& sd, const cv::Mat& readable,
                                       const cv::Mat& counted, const ImageSegments& lines,
                                       const LineEvidenceOptions& options = {});

}  // namespace vkvr::harness
