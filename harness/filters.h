// Edge-preserving window filters for the noise stage (Williams & Uselton 1996,
// Section 4A): median, k-nearest-neighbour mean and alpha-trimmed mean on
// plus, square and octagon windows, applied as a cascade.
//
// Mask and borders: a window only ever holds pixels that are inside the image
// AND non-background (mask != 0). Near the image border or next to background
// the window simply has fewer samples (it is never padded, mirrored or
// zero-filled), so background pixels count nowhere, as the paper asks.
// Background pixels themselves are passed through unchanged.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace vkvr::harness {

enum class WindowShape { Plus, Square, Octagon };

// A window of odd width `size` (3, 5, 7, ...) centred on the pixel.
//   plus:    the centre row and column (2·size − 1 pixels; plus3 = 5 pixels);
//   square:  all size² pixels;
//   octagon: the square with its corners cut, max(|dx|,|dy|) ≤ r and
//            |dx| + |dy| ≤ floor(3r/2), r = size/2 (octagon5 = 21 pixels;
//            octagon3 equals plus3).
struct Window {
  WindowShape shape = WindowShape::Plus;
  int size = 3;
  std::vector<cv::Point> offsets() const;  // centre first
};

enum class FilterKind {
  Median,        // middle of the sorted window (mean of the two middle ones for even counts)
  KNearestMean,  // mean of the k window values closest to the centre value (centre included)
  AlphaTrimmed,  // drop floor(alpha·n/2) from each end of the sorted window, mean of the rest
};

struct FilterStep {
  FilterKind kind = FilterKind::Median;
  Window window;
  double alpha = 0.5;  // AlphaTrimmed: 0 = mean, → 1 = median
  int k = 3;           // KNearestMean
};

// The paper's default: one median pass, then one alpha = 0.5 pass, both on the
// 3×3 plus-sign window (five pixels).
std::vector<FilterStep> defaultCascade();

// Parses "median:plus3,alpha0.5:plus3,knn4:square5" (filters: median,
// alpha<A>, knn<K>; windows: plus<N>, square<N>, octagon<N>). Throws
// InputError naming the bad token.
std::vector<FilterStep> parseCascade(const std::string& text);
std::string toString(const std::vector<FilterStep>& cascade);

// One filter pass over a CV_32F image with a CV_8U mask of the same size.
cv::Mat applyFilter(const cv::Mat& image, const cv::Mat& mask, const FilterStep& step);

// The passes of `cascade` in order.
cv::Mat applyCascade(const cv::Mat& image, const cv::Mat& mask, const std::vector<FilterStep>& cascade);

}  // namespace vkvr::harness
