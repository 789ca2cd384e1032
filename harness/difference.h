// The aggregate difference image diff(A, B) = A − B (B is the benchmark), the
// non-background mask, and the paper's four ways of displaying a difference
// (Williams & Uselton 1996, Section 4).
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "spec/spec.h"

namespace vkvr::harness {

// diff(A, B) = A − B, pixel by pixel (CV_32F).
cv::Mat difference(const cv::Mat& a, const cv::Mat& b);

// The background colour behind every pixel as three CV_32F planes (R, G, B):
// the spec's solid or checkerboard background (vkvr::backgroundColor), or
// black when there is no spec.
std::vector<cv::Mat> backgroundPlanes(cv::Size size, const std::optional<BackgroundSpec>& background);

// CV_8U mask, 255 where the pixel is non-background: some colour channel of A
// or of B differs from the background colour there by more than `tolerance`
// (0 = any difference). Alpha is not looked at. Background pixels (equal to
// the background in both images) count nowhere in any metric.
cv::Mat nonBackgroundMask(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b,
                          const std::vector<cv::Mat>& background, double tolerance = 0.0);

// The "combined" channel: the per-pixel mean of R, G and B. Being linear, its
// difference is the mean of the channel differences, so a bias or blob in one
// channel shows up in combined at a third of its size.
cv::Mat combinedChannel(const std::vector<cv::Mat>& planes);

// Displays, 8-bit (0..255 maps 0..1):
// (a) |d|;
cv::Mat displayAbsolute(const cv::Mat& d);
// (b) d clamped to ±0.5, plus 0.5;
cv::Mat displayClamped(const cv::Mat& d);
// (c) d / 0.5 + 0.5, clamped to [0, 1] (the paper's choice for its figures);
cv::Mat displayScaled(const cv::Mat& d);
// (d) BGR: positive differences red, negative blue, brightness |d| / 0.5 clamped.
cv::Mat displaySigned(const cv::Mat& d);

}  // namespace vkvr::harness
