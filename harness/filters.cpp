#include "filters.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "util/error.h"

namespace vkvr::harness {
namespace {

// Knuth's merge-exchange network (TAOCP 5.2.2, Algorithm M) for any n: a fixed
// list of compare-exchange pairs, so a whole row of windows is sorted with
// branch-free min/max over planes, which the compiler vectorizes.
std::vector<std::pair<int, int>> sortingNetwork(int n) {
  std::vector<std::pair<int, int>> pairs;
  if (n < 2) return pairs;
  int t = 0;
  while ((1 << t) < n) ++t;
  for (int p = 1 << (t - 1); p > 0; p >>= 1) {
    int q = 1 << (t - 1), r = 0, d = p;
    for (;;) {
      for (int i = 0; i < n - d; ++i)
        if ((i & p) == r) pairs.emplace_back(i, i + d);
      if (q == p) break;
      d = q - p;
      q >>= 1;
      r = p;
    }
  }
  return pairs;
}

// The statistic of one sorted window of m values (m ≥ 1) whose centre pixel has value `centre`.
float windowStatistic(const float* sorted, int m, float centre, const FilterStep& step) {
  switch (step.kind) {
    case FilterKind::Median:
      return (m % 2) ? sorted[m / 2] : 0.5f * (sorted[m / 2 - 1] + sorted[m / 2]);
    case FilterKind::AlphaTrimmed: {
      const int trim = std::min(int(std::floor(step.alpha * m / 2.0)), (m - 1) / 2);
      double sum = 0;
      for (int i = trim; i < m - trim; ++i) sum += sorted[i];
      return float(sum / (m - 2 * trim));
    }
    case FilterKind::KNearestMean: {
      const int k = std::clamp(step.k, 1, m);
      int lo = int(std::lower_bound(sorted, sorted + m, centre) - sorted);
      if (lo == m) lo = m - 1;
      int hi = lo;
      double sum = sorted[lo];
      for (int count = 1; count < k; ++count) {
        const bool takeLeft =
            hi + 1 >= m || (lo > 0 && centre - sorted[lo - 1] <= sorted[hi + 1] - centre);
        sum += takeLeft ? sorted[--lo] : sorted[++hi];
      }
      return float(sum / k);
    }
  }
  return centre;
}

}  // namespace

std::vector<cv::Point> Window::offsets() const {
  const int r = size / 2;
  std::vector<cv::Point> out{{0, 0}};
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const bool in = shape == WindowShape::Square   ? true
                      : shape == WindowShape::Plus ? (dx == 0 || dy == 0)
                                                   : std::abs(dx) + std::abs(dy) <= (3 * r) / 2;
      if (in) out.emplace_back(dx, dy);
    }
  return out;
}

std::vector<FilterStep> defaultCascade() {
  FilterStep median{FilterKind::Median, {WindowShape::Plus, 3}, 0.5, 3};
  FilterStep alpha{FilterKind::AlphaTrimmed, {WindowShape::Plus, 3}, 0.5, 3};
  return {median, alpha};
}

std::vector<FilterStep> parseCascade(const std::string& text) {
  std::vector<FilterStep> cascade;
  std::stringstream ss(text);
  std::string token;
  auto bad = [&](const std::string& why) {
    return InputError("", "--filters '" + token + "'",
                      why + " (expected e.g. median:plus3,alpha0.5:plus3,knn3:square5)");
  };
  while (std::getline(ss, token, ',')) {
    const auto colon = token.find(':');
    if (colon == std::string::npos) throw bad("missing ':' between filter and window");
    const std::string filter = token.substr(0, colon), window = token.substr(colon + 1);
    FilterStep step;
    auto number = [&](const std::string& s, size_t from) -> double {
      size_t used = 0;
      double v = 0;
      try {
        v = std::stod(s.substr(from), &used);
      } catch (const std::exception&) {
        throw bad("'" + s + "' lacks a number");
      }
      if (from + used != s.size()) throw bad("trailing characters in '" + s + "'");
      return v;
    };
    if (filter == "median") {
      step.kind = FilterKind::Median;
    } else if (filter.rfind("alpha", 0) == 0) {
      step.kind = FilterKind::AlphaTrimmed;
      step.alpha = number(filter, 5);
      if (!(step.alpha >= 0 && step.alpha <= 1)) throw bad("alpha must lie in [0, 1]");
    } else if (filter.rfind("knn", 0) == 0) {
      step.kind = FilterKind::KNearestMean;
      const double k = number(filter, 3);
      if (k < 1 || k != std::floor(k)) throw bad("knn needs a whole k >= 1");
      step.k = int(k);
    } else {
      throw bad("unknown filter '" + filter + "'");
    }
    size_t digits = window.find_first_of("0123456789");
    const std::string shape = window.substr(0, digits);
    if (shape == "plus") step.window.shape = WindowShape::Plus;
    else if (shape == "square") step.window.shape = WindowShape::Square;
    else if (shape == "octagon") step.window.shape = WindowShape::Octagon;
    else throw bad("unknown window '" + shape + "'");
    if (digits == std::string::npos) throw bad("window needs a size");
    const double size = number(window, digits);
    if (size < 3 || size > 15 || size != std::floor(size) || int(size) % 2 == 0)
      throw bad("window size must be odd, 3 to 15");
    step.window.size = int(size);
    cascade.push_back(step);
  }
  if (cascade.empty()) throw InputError("", "--filters", "empty filter cascade");
  return cascade;
}

std::string toString(const std::vector<FilterStep>& cascade) {
  std::ostringstream os;
  for (size_t i = 0; i < cascade.size(); ++i) {
    const FilterStep& s = cascade[i];
    if (i) os << ',';
    if (s.kind == FilterKind::Median) os << "median";
    else if (s.kind == FilterKind::AlphaTrimmed) os << "alpha" << s.alpha;
    else os << "knn" << s.k;
    os << ':'
       << (s.window.shape == WindowShape::Plus ? "plus" : s.window.shape == WindowShape::Square ? "square" : "octagon")
       << s.window.size;
  }
  return os.str();
}

cv::Mat applyFilter(const cv::Mat& image, const cv::Mat& mask, const FilterStep& step) {
  CV_Assert(image.type() == CV_32F && mask.type() == CV_8U && image.size() == mask.size());
  const std::vector<cv::Point> offsets = step.window.offsets();
  const int n = int(offsets.size()), W = image.cols, H = image.rows;
  const auto network = sortingNetwork(n);
  cv::Mat out(image.size(), CV_32F);

  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
    std::vector<float> planes(size_t(n) * W);
    std::vector<uchar> full(W);
    std::vector<float> local(n);
    std::vector<double> sum(W);
    for (int y = rows.start; y < rows.end; ++y) {
      // Gather the window's shifted rows into planes; full[x] says whether all
      // n samples of x's window are valid (inside and non-background).
      std::fill(full.begin(), full.end(), uchar(1));
      for (int j = 0; j < n; ++j) {
        float* plane = &planes[size_t(j) * W];
        const int yy = y + offsets[j].y, dx = offsets[j].x;
        if (yy < 0 || yy >= H) {
          std::fill(plane, plane + W, 0.0f);
          std::fill(full.begin(), full.end(), uchar(0));
          continue;
        }
        const float* src = image.ptr<float>(yy);
        const uchar* m = mask.ptr<uchar>(yy);
        const int x0 = std::max(0, -dx), x1 = std::min(W, W - dx);
        for (int x = 0; x < x0; ++x) plane[x] = 0.0f, full[x] = 0;
        for (int x = x1; x < W; ++x) plane[x] = 0.0f, full[x] = 0;
        for (int x = x0; x < x1; ++x) {
          plane[x] = src[x + dx];
          full[x] &= uchar(m[x + dx] != 0);
        }
      }
      for (const auto& [a, b] : network) {
        float* pa = &planes[size_t(a) * W];
        float* pb = &planes[size_t(b) * W];
        for (int x = 0; x < W; ++x) {
          const float lo = std::min(pa[x], pb[x]), hi = std::max(pa[x], pb[x]);
          pa[x] = lo;
          pb[x] = hi;
        }
      }
      const float* src = image.ptr<float>(y);
      const uchar* m = mask.ptr<uchar>(y);
      float* dst = out.ptr<float>(y);
      // Full windows of the median (odd n) and the alpha-trimmed mean: the
      // statistic straight from the sorted planes, a whole row at a time.
      bool rowDone = false;
      if (step.kind == FilterKind::Median && n % 2) {
        std::copy_n(&planes[size_t(n / 2) * W], W, dst);
        rowDone = true;
      } else if (step.kind == FilterKind::AlphaTrimmed) {
        const int trim = std::min(int(std::floor(step.alpha * n / 2.0)), (n - 1) / 2);
        std::fill(sum.begin(), sum.end(), 0.0);
        for (int j = trim; j < n - trim; ++j) {
          const float* p = &planes[size_t(j) * W];
          for (int x = 0; x < W; ++x) sum[size_t(x)] += p[x];
        }
        const double kept = n - 2 * trim;  // divide like windowStatistic, so both paths agree bit for bit
        for (int x = 0; x < W; ++x) dst[x] = float(sum[size_t(x)] / kept);
        rowDone = true;
      }
      for (int x = 0; x < W; ++x) {
        if (!m[x]) {
          dst[x] = src[x];
          continue;
        }
        if (full[x] && rowDone) continue;
        int count = 0;
        if (full[x]) {
          for (int j = 0; j < n; ++j) local[count++] = planes[size_t(j) * W + x];
        } else {
          // Partial window (border or background neighbours): only valid samples.
          for (const cv::Point& o : offsets) {
            const int xx = x + o.x, yy = y + o.y;
            if (xx >= 0 && xx < W && yy >= 0 && yy < H && mask.at<uchar>(yy, xx))
              local[count++] = image.at<float>(yy, xx);
          }
          std::sort(local.begin(), local.begin() + count);
        }
        dst[x] = windowStatistic(local.data(), count, src[x], step);
      }
    }
  });
  return out;
}

cv::Mat applyCascade(const cv::Mat& image, const cv::Mat& mask, const std::vector<FilterStep>& cascade) {
  cv::Mat current = image;
  for (const FilterStep& step : cascade) current = applyFilter(current, mask, step);
  return current;
}

}  // namespace vkvr::harness
