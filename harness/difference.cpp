#include "difference.h"

#include <algorithm>
#include <cmath>

#include "camera/camera.h"

namespace vkvr::harness {

cv::Mat difference(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.type() == CV_32F && b.type() == CV_32F && a.size() == b.size());
  return a - b;
}

std::vector<cv::Mat> backgroundPlanes(cv::Size size, const std::optional<BackgroundSpec>& background) {
  std::vector<cv::Mat> planes(3);
  for (auto& p : planes) p = cv::Mat::zeros(size, CV_32F);
  if (!background) return planes;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const glm::dvec3 c = backgroundColor(*background, x, y);
      for (int k = 0; k < 3; ++k) planes[k].at<float>(y, x) = float(c[k]);
    }
  return planes;
}

cv::Mat nonBackgroundMask(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b,
                          const std::vector<cv::Mat>& background, double tolerance) {
  cv::Mat mask(a[0].size(), CV_8U);
  // |a - background| > tolerance in float, as cv::compare does with a float
  // image and a scalar (it converts the scalar to float).
  const float tol = float(tolerance);
  cv::parallel_for_(cv::Range(0, mask.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      uchar* m = mask.ptr<uchar>(y);
      std::fill(m, m + mask.cols, uchar(0));
      for (int k = 0; k < 3; ++k) {
        const float *pa = a[k].ptr<float>(y), *pb = b[k].ptr<float>(y), *bg = background[k].ptr<float>(y);
        for (int x = 0; x < mask.cols; ++x)
          if (std::abs(pa[x] - bg[x]) > tol || std::abs(pb[x] - bg[x]) > tol) m[x] = 255;
      }
    }
  });
  return mask;
}

cv::Mat combinedChannel(const std::vector<cv::Mat>& planes) {
  return (planes[0] + planes[1] + planes[2]) * (1.0 / 3.0);
}

namespace {
cv::Mat to8(const cv::Mat& unit) {
  cv::Mat out;
  unit.convertTo(out, CV_8U, 255.0);  // saturating, rounds
  return out;
}
}  // namespace

cv::Mat displayAbsolute(const cv::Mat& d) { return to8(cv::abs(d)); }

cv::Mat displayClamped(const cv::Mat& d) {
  cv::Mat c = cv::max(cv::min(d, 0.5), -0.5);
  return to8(c + 0.5);
}

cv::Mat displayScaled(const cv::Mat& d) { return to8(d / 0.5 + 0.5); }

cv::Mat displaySigned(const cv::Mat& d) {
  cv::Mat pos = to8(cv::max(d, 0.0) / 0.5), neg = to8(cv::max(-d, 0.0) / 0.5);
  cv::Mat out;
  cv::merge(std::vector<cv::Mat>{neg, cv::Mat::zeros(d.size(), CV_8U), pos}, out);
  return out;
}

}  // namespace vkvr::harness
