#include "filters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "util/error.h"

using namespace vkvr::harness;

namespace {

// The 5×5 array the hand-worked answers below refer to (row y, column x).
cv::Mat knownArray() {
  const float v[25] = {9, 1, 7, 3, 5,  //
                       2, 8, 4, 6, 0,  //
                       5, 3, 9, 1, 7,  //
                       6, 2, 0, 8, 4,  //
                       1, 7, 3, 5, 9};
  return cv::Mat(5, 5, CV_32F, const_cast<float*>(v)).clone();
}

FilterStep step(FilterKind kind, WindowShape shape, int size, double alpha = 0.5, int k = 3) {
  return FilterStep{kind, {shape, size}, alpha, k};
}

const cv::Mat kAll(5, 5, CV_8U, cv::Scalar(255));

}  // namespace

TEST(Window, ShapesHaveTheExpectedPixelCounts) {
  EXPECT_EQ(5u, (Window{WindowShape::Plus, 3}.offsets().size()));
  EXPECT_EQ(9u, (Window{WindowShape::Plus, 5}.offsets().size()));
  EXPECT_EQ(9u, (Window{WindowShape::Square, 3}.offsets().size()));
  EXPECT_EQ(25u, (Window{WindowShape::Square, 5}.offsets().size()));
  EXPECT_EQ(21u, (Window{WindowShape::Octagon, 5}.offsets().size()));  // 5×5 minus 4 corners
  EXPECT_EQ(37u, (Window{WindowShape::Octagon, 7}.offsets().size()));  // 7×7 minus 3 per corner
  auto o3 = Window{WindowShape::Octagon, 3}.offsets(), p3 = Window{WindowShape::Plus, 3}.offsets();
  auto less = [](cv::Point a, cv::Point b) { return a.y < b.y || (a.y == b.y && a.x < b.x); };
  std::sort(o3.begin(), o3.end(), less);
  std::sort(p3.begin(), p3.end(), less);
  EXPECT_EQ(p3, o3);
  EXPECT_EQ(cv::Point(0, 0), (Window{WindowShape::Square, 5}.offsets().front()));
}

TEST(Filters, MedianOnPlusWindowOfKnownArray) {
  const cv::Mat out = applyFilter(knownArray(), kAll, step(FilterKind::Median, WindowShape::Plus, 3));
  // (2,2): {9, up 4, down 0, left 3, right 1} -> sorted 0 1 3 4 9 -> 3.
  EXPECT_FLOAT_EQ(3.0f, out.at<float>(2, 2));
  // (1,1): {8, 1, 3, 2, 4} -> 1 2 3 4 8 -> 3.
  EXPECT_FLOAT_EQ(3.0f, out.at<float>(1, 1));
  // Corner (0,0): the window shrinks to {9, right 1, down 2} -> 2.
  EXPECT_FLOAT_EQ(2.0f, out.at<float>(0, 0));
  // Edge (2,0) (x=2, y=0): {7, 1, 3, 4} -> even count, mean of 3 and 4.
  EXPECT_FLOAT_EQ(3.5f, out.at<float>(0, 2));
}

TEST(Filters, MedianOnSquareWindowOfKnownArray) {
  const cv::Mat out = applyFilter(knownArray(), kAll, step(FilterKind::Median, WindowShape::Square, 3));
  // (2,2): 8 4 6 / 3 9 1 / 2 0 8 -> 0 1 2 3 4 6 8 8 9 -> 4.
  EXPECT_FLOAT_EQ(4.0f, out.at<float>(2, 2));
}

TEST(Filters, AlphaTrimmedMeanOfKnownArray) {
  // alpha = 0.5 on 5 samples trims floor(0.5·5/2) = 1 from each end: mean of 1, 3, 4.
  const cv::Mat out = applyFilter(knownArray(), kAll, step(FilterKind::AlphaTrimmed, WindowShape::Plus, 3, 0.5));
  EXPECT_FLOAT_EQ(8.0f / 3.0f, out.at<float>(2, 2));
  // alpha = 0 is the plain mean: (9 + 4 + 0 + 3 + 1) / 5.
  const cv::Mat mean = applyFilter(knownArray(), kAll, step(FilterKind::AlphaTrimmed, WindowShape::Plus, 3, 0.0));
  EXPECT_FLOAT_EQ(17.0f / 5.0f, mean.at<float>(2, 2));
  // alpha = 1 trims to the median.
  const cv::Mat med = applyFilter(knownArray(), kAll, step(FilterKind::AlphaTrimmed, WindowShape::Plus, 3, 1.0));
  EXPECT_FLOAT_EQ(3.0f, med.at<float>(2, 2));
}

TEST(Filters, KNearestNeighbourMeanOfKnownArray) {
  // Centre 9; the 3 values closest to it among {9, 4, 0, 3, 1}: 9, 4, 3.
  const cv::Mat out = applyFilter(knownArray(), kAll, step(FilterKind::KNearestMean, WindowShape::Plus, 3, 0.5, 3));
  EXPECT_FLOAT_EQ(16.0f / 3.0f, out.at<float>(2, 2));
  // (1,1) centre 8 among {8, 1, 3, 2, 4}, k = 2: 8 and 4.
  const cv::Mat k2 = applyFilter(knownArray(), kAll, step(FilterKind::KNearestMean, WindowShape::Plus, 3, 0.5, 2));
  EXPECT_FLOAT_EQ(6.0f, k2.at<float>(1, 1));
}

TEST(Filters, BackgroundPixelsCountNowhere) {
  cv::Mat mask = kAll.clone();
  mask.at<uchar>(1, 2) = 0;  // the pixel above (2,2)
  cv::Mat in = knownArray();
  const cv::Mat out = applyFilter(in, mask, step(FilterKind::Median, WindowShape::Plus, 3));
  // (2,2) now sees {9, 0, 3, 1}: median (1 + 3) / 2.
  EXPECT_FLOAT_EQ(2.0f, out.at<float>(2, 2));
  // The background pixel is passed through; changing its value changes nothing else.
  EXPECT_FLOAT_EQ(4.0f, out.at<float>(1, 2));
  in.at<float>(1, 2) = 1000.0f;
  const cv::Mat out2 = applyFilter(in, mask, step(FilterKind::Median, WindowShape::Plus, 3));
  cv::Mat diff = out2 != out;
  EXPECT_EQ(1, cv::countNonZero(diff));
}

// Independent reference: gather, std::sort, textbook definitions.
float reference(const cv::Mat& img, const cv::Mat& mask, int x, int y, const FilterStep& s) {
  std::vector<float> v;
  for (cv::Point o : s.window.offsets()) {
    const int xx = x + o.x, yy = y + o.y;
    if (xx >= 0 && yy >= 0 && xx < img.cols && yy < img.rows && mask.at<uchar>(yy, xx)) v.push_back(img.at<float>(yy, xx));
  }
  std::sort(v.begin(), v.end());
  const int n = int(v.size());
  const float c = img.at<float>(y, x);
  if (s.kind == FilterKind::Median) return n % 2 ? v[n / 2] : 0.5f * (v[n / 2 - 1] + v[n / 2]);
  if (s.kind == FilterKind::AlphaTrimmed) {
    const int t = std::min(int(s.alpha * n / 2), (n - 1) / 2);
    double sum = 0;
    for (int i = t; i < n - t; ++i) sum += v[i];
    return float(sum / (n - 2 * t));
  }
  // k nearest by |v - c|; ties do not matter for the mean when values are distinct.
  std::vector<float> d = v;
  std::sort(d.begin(), d.end(), [c](float a, float b) { return std::abs(a - c) < std::abs(b - c); });
  const int k = std::min(s.k, n);
  double sum = 0;
  for (int i = 0; i < k; ++i) sum += d[i];
  return float(sum / k);
}

TEST(Filters, MatchBruteForceOnRandomImagesWithMasks) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  cv::Mat img(23, 31, CV_32F), mask(23, 31, CV_8U);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      img.at<float>(y, x) = u(rng);
      mask.at<uchar>(y, x) = u(rng) > -0.7f ? 255 : 0;
    }
  for (WindowShape shape : {WindowShape::Plus, WindowShape::Square, WindowShape::Octagon})
    for (int size : {3, 5, 7})
      for (FilterKind kind : {FilterKind::Median, FilterKind::AlphaTrimmed, FilterKind::KNearestMean}) {
        const FilterStep s = step(kind, shape, size, 0.3, 4);
        const cv::Mat out = applyFilter(img, mask, s);
        for (int y = 0; y < img.rows; ++y)
          for (int x = 0; x < img.cols; ++x) {
            const float expected = mask.at<uchar>(y, x) ? reference(img, mask, x, y, s) : img.at<float>(y, x);
            ASSERT_NEAR(expected, out.at<float>(y, x), 1e-6f)
                << toString({s}) << " at (" << x << ", " << y << ")";
          }
      }
}

TEST(Filters, PreserveConstantsAndStepEdges) {
  cv::Mat edge(16, 16, CV_32F, cv::Scalar(0.0));
  edge(cv::Rect(8, 0, 8, 16)) = 0.75;
  for (const FilterStep& s : defaultCascade()) {
    const cv::Mat c = applyFilter(cv::Mat(9, 9, CV_32F, cv::Scalar(0.3)), cv::Mat(9, 9, CV_8U, cv::Scalar(255)), s);
    EXPECT_EQ(0, cv::countNonZero(c != 0.3f));
  }
  // The paper's cascade keeps a straight step edge exactly (a mean filter would blur it).
  const cv::Mat out = applyCascade(edge, cv::Mat(16, 16, CV_8U, cv::Scalar(255)), defaultCascade());
  EXPECT_EQ(0, cv::countNonZero(out != edge));
  // ... and removes an isolated spike entirely.
  cv::Mat spike(9, 9, CV_32F, cv::Scalar(0.0));
  spike.at<float>(4, 4) = 1.0f;
  EXPECT_EQ(0, cv::countNonZero(applyCascade(spike, cv::Mat(9, 9, CV_8U, cv::Scalar(255)), defaultCascade())));
}

TEST(Cascade, ParsesAndPrints) {
  EXPECT_EQ("median:plus3,alpha0.5:plus3", toString(defaultCascade()));
  const auto c = parseCascade("median:plus3,alpha0.5:plus3");
  EXPECT_EQ(toString(defaultCascade()), toString(c));
  const auto k = parseCascade("knn4:octagon5,median:square7");
  ASSERT_EQ(2u, k.size());
  EXPECT_EQ(FilterKind::KNearestMean, k[0].kind);
  EXPECT_EQ(4, k[0].k);
  EXPECT_EQ(WindowShape::Octagon, k[0].window.shape);
  EXPECT_EQ(7, k[1].window.size);
  for (const char* bad : {"", "mean:plus3", "median:plus4", "median", "alpha2:plus3", "median:disc3",
                          "knn0:plus3", "knn2.5:plus3", "median:plus3x", "alpha:plus3"})
    EXPECT_THROW(parseCascade(bad), vkvr::InputError) << bad;
}
