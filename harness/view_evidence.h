// View-aligned structure (Williams & Uselton 1996, Section 4C): structure
// tied to the viewing geometry rather than to the data. Two kinds:
//  - image rows and columns (scan-line, tile and interpolation artifacts):
//    single rows or columns that kink or step against the rest, or a
//    periodic pattern of them;
//  - surfaces of constant depth (slices, fixed-step sampling shells: wood
//    grain): SD that oscillates with the depth at which the rays meet the
//    volume's boundary, found as a peak in the Fourier transform of SD over
//    that depth ("Fourier transform analysis" is among the paper's feature
//    extraction techniques). docs/alignment.md, "View".
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "boundary_depth.h"

namespace vkvr::harness {

// Rows and columns. For row r, SD read at whole pixels, the kink and step of
// line_evidence.h across the row (reads in rows r-3..r+3) are averaged along
// it as t statistics (the mean over its standard error from the spread along
// the row, so that rows through strong structure do not stand out for it).
// A row stands out when the row-to-row high-pass of t (the kink operator
// across rows, blind to t varying smoothly from row to row) is an outlier:
// |h| over 1.4826 MAD of all rows' h (a pattern of more than about one row in
// twelve inflates the MAD and is missed). Likewise columns. Lines of the data within a few degrees of an axis stand out as
// well as the rows they run along, so the axis must beat the same rows
// turned 1, 2 and 3 degrees either way by half again in z; rows along which
// projected edges run (`dataRows`, `dataColumns`: true to skip) are the grid's,
// not the view's. z: the strongest as a standard normal deviate after the
// Bonferroni correction for all of these (z = 5: p = 2.9e-7 overall).
struct RowColumnEvidence {
  double z = 0.0;
  std::vector<int> rows, columns;  // those standing out on their own at z >= 5
};

RowColumnEvidence rowColumnEvidence(const cv::Mat& sd, const cv::Mat& readable, const cv::Mat& counted,
                                    const std::vector<bool>& dataRows = {}, const std::vector<bool>& dataColumns = {});

// Depth shells. For one depth field D (CV_32F, NaN where undefined), the
// counted pixels' SD summed in fine bins of D and Fourier transformed, for
// each half of the pixels by (i + j) parity: at f cycles per unit of depth,
// from 6 cycles over the pixels' depth range up to a period of 6 px at the
// median depth gradient (finer patterns are a mesh's own edge spacing at such
// sizes). An oscillation with D has the same phase in both halves; chance
// (and correlated noise on a flat face) gives independent phases. So the
// statistic is the cross-spectrum's real part in units of the halves' local
// background (the median power of the 16 frequencies around, over ln 2),
// Laplace under "SD ignores D" (P(> c) = e^{-2c} / 2); zPhase is the largest
// c's p-value, corrected for the frequencies, as a normal deviate. SD smooth
// over a few pixels (a blob's remains, filtered noise) has the same values
// in both halves and breaks that null, so the largest c must also stand out
// against the largest c with D moved under SD by 32 rigid motions (a Gumbel
// fitted to them: zMotion, taken where zPhase reaches motionFromZ, which
// must be at most the class threshold: below it the smaller cannot reach
// it); z is the smaller.
// When a pattern of the data (`dataPatterns`, any type: the projected edges
// drawn, the checkerboard's squares) is itself periodic in D at that
// frequency, half of it or twice it (p <= 0.01: a regular grid on a flat
// boundary, a checkerboard behind a tilted face), the oscillation is its:
// z = 0, dataPeriodic.
// amplitude, phase: of SD's modulation A cos(2 pi D / step + phase).
struct DepthShellEvidence {
  double z = 0.0;      // the smaller of the two below
  double zPhase = 0.0;   // the parity halves' phase coherence
  double zMotion = 0.0;  // the same against D moved under SD (taken where zPhase >= motionFromZ; else 0)
  double stepWorld = 0.0;  // 1 / f at the peak, in world units of depth
  double periodPx = 0.0;   // the same in pixels at the median depth gradient
  double amplitude = 0.0, phase = 0.0;
  bool dataPeriodic = false;
  std::string field;       // which depth field
};

// The depth-shell motion null's rigid motions over one counted mask: the
// pixel each counted pixel reads D at under each motion. They depend on the
// mask alone, so one table serves every depth field and every channel over
// that mask; built on first use (once, thread-safe): most masks never need it.
class DepthShellMotions {
 public:
  static constexpr int kMotions = 32;
  explicit DepthShellMotions(const cv::Mat& counted) : counted_(counted) {}
  // Motion k's moved pixel (j * cols + i) of each counted pixel in row-major
  // order; -1 where it falls outside the image.
  const std::vector<int32_t>& moved(int k) const;

  // What the channels' depth-shell tests over this mask also share, built on
  // first use (thread-safe): the mask's smoothing weight and, per depth field,
  // its band, bins and the data patterns' transforms (view_evidence.cpp).
  struct Shared;
  Shared& shared() const;

 private:
  cv::Mat counted_;
  mutable std::once_flag built_, sharedBuilt_;
  mutable std::vector<std::vector<int32_t>> moved_;
  mutable std::shared_ptr<Shared> shared_;
};

// The strongest over a boundary's depth fields (entry and exit; depth and,
// in perspective, distance from the eye), Bonferroni-corrected for their
// number, on SD less its smooth part (a 4 px Gaussian over the counted
// pixels: a blob's depth sums would carry the depth histogram's own shape
// into the spectrum).
// `motions`: over `counted`, shared by the caller's channels (none: built here).
DepthShellEvidence depthShellEvidence(const cv::Mat& sd, const cv::Mat& counted, const BoundaryDepth& depth,
                                      bool perspective, const std::vector<cv::Mat>& dataPatterns, double motionFromZ,
                                      const DepthShellMotions* motions = nullptr);

// Standard normal deviate of an upper tail probability, and back (clamped so
// that p = 1 gives 0 and tiny p stay finite).
double zOfP(double p);
double pOfZ(double z);

}  // namespace vkvr::harness
