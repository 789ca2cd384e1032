#include "view_evidence.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <list>
#include <mutex>
#include <numbers>
#include <optional>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "line_evidence.h"

namespace vkvr::harness {
namespace {

// The finest depth pattern looked for, in pixels. Finer ones are where a
// mesh's own edges lie a few pixels apart (the blunt fin at 512^2: its
// gouraud error, on the edges, peaks at a depth period of 3.2 px on its flat
// far boundary), and the grid test's business.
constexpr double kMinPeriodPx = 6.0;

// The median, reordering v.
double medianInPlace(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double median(std::vector<double> v) { return medianInPlace(v); }

double rms(const cv::Mat& sd, const cv::Mat& counted) {
  double s = 0.0;
  int64_t n = 0;
  for (int j = 0; j < sd.rows; ++j)
    for (int i = 0; i < sd.cols; ++i)
      if (counted.at<uint8_t>(j, i)) s += double(sd.at<float>(j, i)) * sd.at<float>(j, i), ++n;
  return n ? std::sqrt(s / double(n)) : 0.0;
}

// One family of parallel lines: rows, or rows sheared by `slope` (line r
// reads pixel (i, r + round(slope (i - W/2)))), with SD read at whole pixels.
// Per line, the kink and step across it (reads in the lines r-3..r+3)
// averaged along it, as t statistics (the mean over its standard error from
// the spread along the line: lines through strong structure are not lines
// that stand out); 0 where the mean is below the floor; n = 0 where fewer
// than 16 pixels count.
struct Profile {
  std::vector<double> t[2];
  std::vector<int> n;
};

// Per pixel (y, i), the kink and step across row y there (reads (y-3..y+3,
// i)), valid where the pixel counts and its reads are readable: the same for
// every family of lines (rows and sheared rows read the same columns).
struct AcrossRows {
  cv::Mat kink, step, valid;  // CV_64F, CV_64F (set where valid), CV_8U
};

AcrossRows acrossRows(const cv::Mat& sd, const cv::Mat& readable, const cv::Mat& counted) {
  // kink and step are read only where valid: left unset elsewhere.
  AcrossRows a{cv::Mat(sd.size(), CV_64F), cv::Mat(sd.size(), CV_64F), cv::Mat::zeros(sd.size(), CV_8U)};
  float f[7];
  const float* sdRows[7];
  const uint8_t* readableRows[7];
  for (int y = 3; y + 3 < sd.rows; ++y) {
    for (int t = -3; t <= 3; ++t) sdRows[t + 3] = sd.ptr<float>(y + t), readableRows[t + 3] = readable.ptr<uint8_t>(y + t);
    const uint8_t* countedRow = counted.ptr<uint8_t>(y);
    double* kink = a.kink.ptr<double>(y);
    double* step = a.step.ptr<double>(y);
    uint8_t* valid = a.valid.ptr<uint8_t>(y);
    for (int i = 0; i < sd.cols; ++i) {
      if (!countedRow[i]) continue;
      bool ok = true;
      for (int t = 0; t < 7 && ok; ++t) ok = readableRows[t][i] != 0, f[t] = sdRows[t][i];
      if (!ok) continue;
      kink[i] = kinkAcross(f + 3);
      step[i] = stepAcross(f + 3);
      valid[i] = 1;
    }
  }
  return a;
}

Profile lineProfile(const AcrossRows& a, double floor, double slope, const std::vector<bool>& skip) {
  const int rows = a.valid.rows, cols = a.valid.cols;
  Profile p;
  for (int m = 0; m < 2; ++m) p.t[m].assign(size_t(rows), 0.0);
  p.n.assign(size_t(rows), 0);
  // The line's runs of columns at one row offset (shift), each read along a
  // row of the maps.
  struct Run {
    int shift, begin, end;
  };
  std::vector<Run> runs;
  for (int i = 0; i < cols; ++i) {
    const int shift = int(std::lround(slope * (i - 0.5 * cols)));
    if (runs.empty() || runs.back().shift != shift) runs.push_back({shift, i, i});
    runs.back().end = i + 1;
  }
  for (int r = 0; r < rows; ++r) {
    if (size_t(r) < skip.size() && skip[size_t(r)]) continue;
    double sum[2] = {0.0, 0.0}, squares[2] = {0.0, 0.0};
    int n = 0;
    for (const Run& run : runs) {
      const int y = r + run.shift;
      if (y < 0 || y >= rows) continue;
      const uint8_t* valid = a.valid.ptr<uint8_t>(y);
      const double* kink = a.kink.ptr<double>(y);
      const double* step = a.step.ptr<double>(y);
      for (int i = run.begin; i < run.end; ++i) {
        if (!valid[i]) continue;
        const double v[2] = {kink[i], step[i]};
        for (int m = 0; m < 2; ++m) sum[m] += v[m], squares[m] += v[m] * v[m];
        ++n;
      }
    }
    if (n < 16) continue;
    p.n[size_t(r)] = n;
    for (int m = 0; m < 2; ++m) {
      const double mean = sum[m] / n, spread = std::sqrt(std::max(0.0, squares[m] / n - mean * mean));
      if (std::abs(mean) > floor && spread > 0.0) p.t[m][size_t(r)] = mean / (spread / std::sqrt(double(n)));
    }
  }
  return p;
}

// A family's lines that stand out: for each measure, h = t less the median
// of t over the 17 lines around (a single line's artifact spreads over seven,
// so the median ignores it, and t varying smoothly from line to line, as under
// a smooth blob, cancels); |z| = |h| / (1.4826 MAD of h over all lines).
struct FamilyStatistics {
  std::vector<std::pair<int, double>> z;  // (line, |z|)
  int tests = 0;
  double largest = 0.0;  // the largest |z|, uncapped (p saturates)
  double p() const { return tests > 0 ? std::min(1.0, 2.0 * tests * pOfZ(largest)) : 1.0; }
};

FamilyStatistics familyStatistics(const Profile& p) {
  FamilyStatistics s;
  const int rows = int(p.n.size());
  for (int m = 0; m < 2; ++m) {
    std::vector<double> h(size_t(rows), 0.0), absH;
    std::vector<bool> has(size_t(rows), false);
    std::vector<double> around;
    for (int r = 0; r < rows; ++r) {
      if (p.n[size_t(r)] == 0) continue;
      around.clear();
      for (int q = std::max(0, r - 8); q <= std::min(rows - 1, r + 8); ++q)
        if (p.n[size_t(q)] > 0) around.push_back(p.t[m][size_t(q)]);
      if (around.size() < 9) continue;
      h[size_t(r)] = p.t[m][size_t(r)] - medianInPlace(around), has[size_t(r)] = true;
      absH.push_back(std::abs(h[size_t(r)]));
    }
    if (absH.size() < 32) continue;
    const double scale = 1.4826 * median(absH);
    if (!(scale > 0.0)) continue;
    s.tests += int(absH.size());
    for (int r = 0; r < rows; ++r)
      if (has[size_t(r)])
        s.z.emplace_back(r, std::abs(h[size_t(r)]) / scale), s.largest = std::max(s.largest, std::abs(h[size_t(r)]) / scale);
  }
  return s;
}

}  // namespace

double pOfZ(double z) { return 0.5 * std::erfc(z / std::numbers::sqrt2); }

double zOfP(double p) {
  if (!(p < 0.5)) return 0.0;
  p = std::max(p, 1e-300);
  // Bisection on the monotone pOfZ: exact enough and simple.
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (pOfZ(mid) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

RowColumnEvidence rowColumnEvidence(const cv::Mat& sd, const cv::Mat& readable, const cv::Mat& counted,
                                    const std::vector<bool>& dataRows, const std::vector<bool>& dataColumns) {
  CV_Assert(sd.type() == CV_32F && readable.type() == CV_8U && counted.type() == CV_8U && sd.size() == readable.size() &&
            sd.size() == counted.size());
  RowColumnEvidence e;
  // Mean kinks and steps below a hundredth of RMS(SD) are not structure: the
  // floor keeps a smooth SD (whose kinks are tiny but coherent along a row)
  // from scoring.
  const double floor = 1e-2 * rms(sd, counted);
  // Rows, then columns (the transposed images' rows).
  const cv::Mat images[2][3] = {{sd, readable, counted}, {sd.t(), readable.t(), counted.t()}};
  const std::vector<bool>* skip[2] = {&dataRows, &dataColumns};
  double bestZ = 0.0;
  FamilyStatistics axes[2];
  for (int axis = 0; axis < 2; ++axis) {
    const cv::Mat* im = images[axis];
    const AcrossRows across = acrossRows(im[0], im[1], im[2]);
    const FamilyStatistics& s = axes[axis] = familyStatistics(lineProfile(across, floor, 0.0, *skip[axis]));
    double z = zOfP(std::min(1.0, 2.0 * s.p()));  // corrected for rows and columns
    // Lines of the data (projected edges, say) within a few degrees of the
    // axis stand out as well as the rows they run along; a row artifact
    // stands out on the row only. So the axis must beat the same lines turned
    // 1, 2 and 3 degrees either way by half again in |z|.
    if (z >= 3.0)
      for (double degrees : {-3.0, -2.0, -1.0, 1.0, 2.0, 3.0}) {
        const double slope = std::tan(degrees * std::numbers::pi / 180.0);
        if (s.largest < 1.5 * familyStatistics(lineProfile(across, floor, slope, {})).largest) z = 0.0;
      }
    bestZ = std::max(bestZ, z);
  }
  e.z = bestZ;
  // The rows and columns that stand out on their own (corrected p <= 2.9e-7),
  // where the axis decided.
  if (e.z > 0.0)
    for (int axis = 0; axis < 2; ++axis) {
      const FamilyStatistics& s = axes[axis];
      std::vector<int>& list = axis == 0 ? e.rows : e.columns;
      for (const auto& [line, value] : s.z)
        if (2.0 * s.tests * pOfZ(value) <= pOfZ(5.0)) list.push_back(line);
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }
  return e;
}

namespace {

// A depth field over the counted pixels: its range, median gradient and the
// frequencies looked at (j / range cycles per unit of depth, j in [first,
// last]); empty when too few pixels or too little range for 16 of them.
struct DepthBand {
  double lo = 0.0, range = 0.0, gradient = 0.0;
  int first = 6, last = 0, bins = 0;
  int64_t pixels = 0;
  bool empty() const { return last < first + 16; }
};

// The band's frequencies and bins from its range, gradient and pixels.
DepthBand frequencies(DepthBand band) {
  if (band.pixels < 256 || !(band.range > 0.0) || !(band.gradient > 0.0)) return band;
  // Up to a period of kMinPeriodPx at the median gradient; bins four to a
  // cycle at the highest frequency.
  band.last = int(std::floor(band.range / (kMinPeriodPx * band.gradient)));
  band.bins = 1;
  while (band.bins < 4 * band.last) band.bins *= 2;
  return band;
}

DepthBand depthBand(const cv::Mat& counted, const cv::Mat& depth) {
  DepthBand band;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  std::vector<double> gradients;
  for (int j = 0; j < depth.rows; ++j)
    for (int i = 0; i < depth.cols; ++i) {
      const float d = depth.at<float>(j, i);
      if (!counted.at<uint8_t>(j, i) || !std::isfinite(d)) continue;
      lo = std::min(lo, double(d)), hi = std::max(hi, double(d)), ++band.pixels;
      if (i + 1 < depth.cols && j + 1 < depth.rows && std::isfinite(depth.at<float>(j, i + 1)) &&
          std::isfinite(depth.at<float>(j + 1, i)) && (i + j) % 7 == 0)
        gradients.push_back(std::hypot(depth.at<float>(j, i + 1) - d, depth.at<float>(j + 1, i) - d));
    }
  band.lo = lo, band.range = hi - lo, band.gradient = median(gradients);
  return frequencies(band);
}

// Each pixel's depth bin in the band, -1 where it is not counted or has no
// depth: the same for every transform of one depth field.
cv::Mat depthBins(const cv::Mat& counted, const cv::Mat& depth, const DepthBand& band) {
  cv::Mat bins(depth.size(), CV_32S, cv::Scalar(-1));
  for (int j = 0; j < depth.rows; ++j)
    for (int i = 0; i < depth.cols; ++i) {
      const float d = depth.at<float>(j, i);
      if (counted.at<uint8_t>(j, i) && std::isfinite(d))
        bins.at<int32_t>(j, i) = std::min(band.bins - 1, int((d - band.lo) / band.range * band.bins));
    }
  return bins;
}

// The Fourier transform (complex, 1 x bins) of `values` summed in their depth
// bins, over the binned pixels with (i + j) % 2 == parity (all of them for
// parity -1), with the sum of their squares.
cv::Mat depthTransform(const cv::Mat& values, const cv::Mat& bins, const DepthBand& band, int parity,
                       double& squares) {
  std::vector<double> h(size_t(band.bins), 0.0);
  squares = 0.0;
  for (int j = 0; j < values.rows; ++j) {
    const int32_t* b = bins.ptr<int32_t>(j);
    const float* v = values.ptr<float>(j);
    for (int i = 0; i < values.cols; ++i) {
      if (b[i] < 0 || (parity >= 0 && (i + j) % 2 != parity)) continue;
      h[size_t(b[i])] += v[i];
      squares += double(v[i]) * v[i];
    }
  }
  cv::Mat spectrum;
  cv::dft(cv::Mat(h).reshape(1, 1), spectrum, cv::DFT_COMPLEX_OUTPUT);
  return spectrum;
}

double powerAt(const cv::Mat& spectrum, int k) {
  const cv::Vec2d c = spectrum.at<cv::Vec2d>(0, k);
  return c[0] * c[0] + c[1] * c[1];
}

// The local background power at frequency k: the median over the 16
// frequencies around it, over ln 2 (the mean of an exponential).
double background(const cv::Mat& spectrum, int k, const DepthBand& band) {
  std::vector<double> around;
  for (int q = k - 8; q <= k + 8; ++q)
    if (q != k && q >= 1 && q < band.bins / 2) around.push_back(powerAt(spectrum, q));
  return median(around) / std::numbers::ln2;
}

// g at frequency k: its power over the local background (exponential under
// "no pattern").
double peakness(const cv::Mat& spectrum, int k, const DepthBand& band) {
  const double b = background(spectrum, k, band);
  return b > 0.0 ? powerAt(spectrum, k) / b : 0.0;
}

// The phase-coherent peak of SD over one depth field D. The two halves of
// the pixels by (i + j) parity see the same depths with independent noise:
// an oscillation with depth has the same phase in both, a chance peak does
// not. So the statistic is the cross-spectrum's real part, Re(X1 conj X2) /
// (s1 s2) with s^2 each half's local background power (the median of the 16
// frequencies around, over ln 2), at the frequency where it is largest; for
// independent halves it is Laplace: P(> c) = e^{-2c} / 2.
struct CoherentPeak {
  DepthBand band;
  cv::Mat bins, spectra[2];
  double c = 0.0;
  int k = 0;  // 0: none
};

// The largest c over the band's frequencies.
void largestCoherence(CoherentPeak& peak) {
  const DepthBand& band = peak.band;
  for (int k = band.first; k <= band.last; ++k) {
    const double s1 = std::sqrt(background(peak.spectra[0], k, band)), s2 = std::sqrt(background(peak.spectra[1], k, band));
    if (!(s1 > 0.0) || !(s2 > 0.0)) continue;
    const cv::Vec2d x1 = peak.spectra[0].at<cv::Vec2d>(0, k), x2 = peak.spectra[1].at<cv::Vec2d>(0, k);
    const double c = (x1[0] * x2[0] + x1[1] * x2[1]) / (s1 * s2);
    if (c > peak.c) peak.c = c, peak.k = k;
  }
}

// `band` and `bins`: depthBand and depthBins of the counted pixels' depth
// field (the same for every SD over them).
CoherentPeak coherentPeak(const cv::Mat& sd, const DepthBand& band, const cv::Mat& bins) {
  CoherentPeak peak;
  peak.band = band;
  if (band.empty()) return peak;
  peak.bins = bins;
  double squares[2] = {0.0, 0.0};
  peak.spectra[0] = depthTransform(sd, peak.bins, band, 1, squares[0]);
  peak.spectra[1] = depthTransform(sd, peak.bins, band, 0, squares[1]);
  if (squares[0] > 0.0 && squares[1] > 0.0) largestCoherence(peak);
  return peak;
}

// A data pattern's depth transform over one field's bins (patternSquares:
// the sum of its squares; 0: no pattern there).
struct PatternTransform {
  const void* key = nullptr;
  cv::Mat spectrum;
  double squares = 0.0;
};

// One depth field over the mask: its band and bins, and the data patterns'
// transforms over them, each taken once for all the channels.
struct FieldShared {
  const void* key = nullptr;
  std::once_flag built;
  DepthBand band;
  cv::Mat bins;
  std::mutex patternsMutex;
  std::list<PatternTransform> patterns;
};

}  // namespace

struct DepthShellMotions::Shared {
  std::once_flag weightBuilt;
  cv::Mat countedF, weight;  // the mask as 0/1 floats, and its 4 px Gaussian
  std::mutex fieldsMutex;
  std::list<FieldShared> fields;  // a list: entries stay put while others are added
};

DepthShellMotions::Shared& DepthShellMotions::shared() const {
  std::call_once(sharedBuilt_, [this] { shared_ = std::make_shared<Shared>(); });
  return *shared_;
}

namespace {

// The mask's Gaussian weight (depthShellEvidence's smoothing), once per mask.
const DepthShellMotions::Shared& smoothingWeight(const DepthShellMotions& motions, const cv::Mat& counted) {
  DepthShellMotions::Shared& s = motions.shared();
  std::call_once(s.weightBuilt, [&] {
    counted.convertTo(s.countedF, CV_32F, 1.0 / 255.0);
    cv::GaussianBlur(s.countedF, s.weight, {0, 0}, 4.0);
  });
  return s;
}

// The depth field's band and bins over the mask, once per field (a field is
// known by its pixels' address: the caller's maps outlive the table).
const FieldShared& fieldShared(const DepthShellMotions& motions, const cv::Mat& counted, const cv::Mat& depth) {
  DepthShellMotions::Shared& s = motions.shared();
  FieldShared* f = nullptr;
  {
    const std::lock_guard<std::mutex> lock(s.fieldsMutex);
    for (FieldShared& e : s.fields)
      if (e.key == depth.data) f = &e;
    if (!f) f = &s.fields.emplace_back(), f->key = depth.data;
  }
  std::call_once(f->built, [&] {
    f->band = depthBand(counted, depth);
    if (!f->band.empty()) f->bins = depthBins(counted, depth, f->band);
  });
  return *f;
}

// A data pattern's transform over a field's bins, once per field and pattern.
PatternTransform patternTransform(const FieldShared& field, const cv::Mat& counted, const cv::Mat& pattern) {
  FieldShared& f = const_cast<FieldShared&>(field);
  const std::lock_guard<std::mutex> lock(f.patternsMutex);
  for (const PatternTransform& t : f.patterns)
    if (t.key == pattern.data) return t;
  PatternTransform t;
  t.key = pattern.data;
  cv::Mat values;
  pattern.convertTo(values, CV_32F);
  values -= cv::mean(values, counted)[0];
  t.spectrum = depthTransform(values, f.bins, f.band, -1, t.squares);
  f.patterns.push_back(t);
  return t;
}

// The counted pixels' SD and parity half in row-major order (that of
// DepthShellMotions::moved), listed once for the moved fields of one SD.
struct CountedPixels {
  std::vector<float> value;
  std::vector<uint8_t> half;  // 0 for (i + j) odd: depthTransform's parity 1 comes first
};

CountedPixels countedPixels(const cv::Mat& sd, const cv::Mat& counted) {
  CountedPixels px;
  for (int j = 0; j < sd.rows; ++j)
    for (int i = 0; i < sd.cols; ++i)
      if (counted.at<uint8_t>(j, i)) px.value.push_back(sd.at<float>(j, i)), px.half.push_back((i + j) % 2 ? 0 : 1);
  return px;
}

// One moved field's depths, values and halves, gathered flat; sized once for
// all the motions of a field.
struct MovedField {
  std::vector<float> d, value;
  std::vector<uint8_t> half;
  explicit MovedField(size_t n) : d(n), value(n), half(n) {}
};

// The largest c with D (continuous) moved under SD by motion k. The band's
// gradient is D's own (a rigid motion keeps it). Negative when the moved
// field leaves too few pixels or too little range.
double movedCoherence(const CountedPixels& px, const std::vector<int32_t>& moved, const cv::Mat& depth,
                      double gradient, MovedField& f) {
  const float* field = depth.ptr<float>();
  const size_t n = px.value.size();
  float* d = f.d.data();
  float* value = f.value.data();
  uint8_t* half = f.half.data();
  size_t m = 0;
  float lo = HUGE_VALF, hi = -HUGE_VALF;
  for (size_t p = 0; p < n; ++p) {
    if (moved[p] < 0) continue;
    const float at = field[moved[p]];
    if (!std::isfinite(at)) continue;
    d[m] = at, value[m] = px.value[p], half[m] = px.half[p], ++m;
    lo = std::min(lo, at), hi = std::max(hi, at);
  }
  CoherentPeak peak;
  peak.band.lo = lo, peak.band.range = double(hi) - lo, peak.band.gradient = gradient, peak.band.pixels = int64_t(m);
  peak.band = frequencies(peak.band);
  const DepthBand& band = peak.band;
  if (band.empty()) return -1.0;
  std::vector<double> h[2] = {std::vector<double>(size_t(band.bins), 0.0), std::vector<double>(size_t(band.bins), 0.0)};
  for (size_t q = 0; q < m; ++q)
    h[half[q]][size_t(std::min(band.bins - 1, int((d[q] - band.lo) / band.range * band.bins)))] += value[q];
  for (int half = 0; half < 2; ++half) cv::dft(cv::Mat(h[half]).reshape(1, 1), peak.spectra[half], cv::DFT_COMPLEX_OUTPUT);
  largestCoherence(peak);
  return peak.c;
}

// One depth field's evidence; `px` (the SD's counted pixels, shared by the
// fields of one SD) is listed on first use.
DepthShellEvidence fieldEvidence(const cv::Mat& sd, const cv::Mat& counted, const cv::Mat& depth,
                                 const std::vector<cv::Mat>& dataPatterns, double motionFromZ,
                                 const DepthShellMotions& motions, std::optional<CountedPixels>& px);

}  // namespace

// Turns of 10-30 degrees either way about the counted pixels' centre and
// shifts of 5-20 px, each counted pixel reading D at the nearest pixel of its
// moved position.
const std::vector<int32_t>& DepthShellMotions::moved(int k) const {
  std::call_once(built_, [this] {
    const cv::Moments m = cv::moments(counted_, true);
    const cv::Point2d centre(m.m10 / m.m00, m.m01 / m.m00);
    std::vector<double> x, y;
    for (int j = 0; j < counted_.rows; ++j)
      for (int i = 0; i < counted_.cols; ++i)
        if (counted_.at<uint8_t>(j, i)) x.push_back(i - centre.x), y.push_back(j - centre.y);
    moved_.assign(kMotions, std::vector<int32_t>(x.size()));
    for (int q = 0; q < kMotions; ++q) {
      constexpr double g = 1.32471795724474602596;  // the plastic number: well-spread (u, v)
      const double u = std::fmod(0.5 + (q + 1) / g, 1.0), v = std::fmod(0.5 + (q + 1) / (g * g), 1.0);
      const double angle = (q % 2 ? 1.0 : -1.0) * (10.0 + 20.0 * u) * std::numbers::pi / 180.0;
      const double direction = 2.0 * std::numbers::pi * (q + 0.5) / kMotions, shift = 5.0 + 15.0 * v;
      const double c = std::cos(angle), s = std::sin(angle);
      // + 0.5: the nearest pixel by floor (inside the image, where the moved
      // position is >= 0, the conversion to int; floor(v) < n is v < n).
      const double ox = centre.x + shift * std::cos(direction) + 0.5, oy = centre.y + shift * std::sin(direction) + 0.5;
      const double cols = counted_.cols, rows = counted_.rows;
      for (size_t p = 0; p < x.size(); ++p) {
        const double mx = ox + c * x[p] - s * y[p], my = oy + s * x[p] + c * y[p];
        moved_[size_t(q)][p] =
            !(mx >= 0.0 && my >= 0.0 && mx < cols && my < rows) ? -1 : int(my) * counted_.cols + int(mx);
      }
    }
  });
  return moved_[size_t(k)];
}

namespace {

DepthShellEvidence fieldEvidence(const cv::Mat& sd, const cv::Mat& counted, const cv::Mat& depth,
                                 const std::vector<cv::Mat>& dataPatterns, double motionFromZ,
                                 const DepthShellMotions& motions, std::optional<CountedPixels>& px) {
  CV_Assert(sd.type() == CV_32F && counted.type() == CV_8U && depth.type() == CV_32F && sd.size() == counted.size() &&
            sd.size() == depth.size());
  DepthShellEvidence e;
  const FieldShared& shared = fieldShared(motions, counted, depth);
  const CoherentPeak peak = coherentPeak(sd, shared.band, shared.bins);
  const DepthBand& band = peak.band;
  const cv::Mat* spectra = peak.spectra;
  const int bestK = peak.k;
  if (bestK == 0) return e;
  cv::Mat spectrum = spectra[0] + spectra[1];
  // The data's own patterns (projected edges: a regular grid on a flat
  // boundary; a checkerboard behind a tilted face) periodic in this depth put
  // their structure at the same frequency, or half or twice it: not the view's.
  for (const cv::Mat& pattern : dataPatterns) {
    const PatternTransform t = patternTransform(shared, counted, pattern);
    if (!(t.squares > 0.0)) continue;
    const cv::Mat& patternSpectrum = t.spectrum;
    double g = 0.0;
    int tried = 0;
    for (const int centre : {bestK / 2, bestK, 2 * bestK})
      for (int k = std::max(1, centre - 1); k <= centre + 1 && k < band.bins / 2; ++k, ++tried)
        g = std::max(g, peakness(patternSpectrum, k, band));
    if (tried * std::exp(-g) <= 0.01) {
      e.dataPeriodic = true;
      return e;
    }
  }
  const double p = std::min(1.0, double(band.last - band.first + 1) * 0.5 * std::exp(-2.0 * peak.c));
  e.z = e.zPhase = zOfP(p);
  // The halves are independent for noise independent from pixel to pixel, not
  // for SD smooth over a few pixels (what is left of a blob once its smooth
  // part is taken off; noise after the noise filter): both halves then carry
  // the same values, and where such SD lies along a run of D its depth sums
  // peak in phase. SD that ignores D does the same with D moved under it; an
  // oscillation with D does not. So the peak must also stand out against the
  // same statistic with D moved by kMotions rigid motions (the line tests'
  // motion null) on this very SD. c is the largest over many frequencies of
  // a statistic with an exponential tail (Laplace for independent halves,
  // exponential for identical ones), so its null is a Gumbel, fitted to the
  // moved fields' c by its moments (whatever smooth SD does to the spread,
  // the fit takes up). Both must reject, so z is the smaller. Taken where the
  // phase z reaches motionFromZ (the caller's: at most the class threshold,
  // below which the smaller cannot reach it).
  if (e.zPhase >= motionFromZ) {
    constexpr int kMotions = DepthShellMotions::kMotions;
    if (!px) px = countedPixels(sd, counted);
    const cv::Mat field = depth.isContinuous() ? depth : depth.clone();
    MovedField moved(px->value.size());
    std::vector<double> null;
    for (int k = 0; k < kMotions; ++k)
      if (const double c = movedCoherence(*px, motions.moved(k), field, band.gradient, moved); c >= 0.0)
        null.push_back(c);
    e.zMotion = 0.0;
    if (null.size() >= kMotions / 2) {
      double mean = 0.0, squares = 0.0;
      for (double x : null) mean += x;
      mean /= double(null.size());
      for (double x : null) squares += (x - mean) * (x - mean);
      // Gumbel scale sqrt(6) s / pi, location mean - Euler's gamma scale.
      const double scale = std::sqrt(6.0 * squares / double(null.size() - 1)) / std::numbers::pi;
      if (scale > 0.0) {
        const double location = mean - std::numbers::egamma * scale;
        e.zMotion = zOfP(-std::expm1(-std::exp(-(peak.c - location) / scale)));
      }
    }
    e.z = std::min(e.zPhase, e.zMotion);
  }
  e.stepWorld = band.range / bestK;
  e.periodPx = e.stepWorld / band.gradient;
  // SD ~ A cos(2 pi f (D - lo) + phi): the bin sums' transform at the peak
  // is (A / 2) n e^{i phi} when the depths spread over many cycles; phase is
  // that of A cos(2 pi f D + phase).
  const cv::Vec2d c = spectrum.at<cv::Vec2d>(0, bestK);
  e.amplitude = 2.0 * std::hypot(c[0], c[1]) / double(band.pixels);
  e.phase = std::atan2(c[1], c[0]) - 2.0 * std::numbers::pi * bestK * band.lo / band.range;
  return e;
}

}  // namespace

DepthShellEvidence depthShellEvidence(const cv::Mat& sd, const cv::Mat& counted, const BoundaryDepth& depth,
                                      bool perspective, const std::vector<cv::Mat>& dataPatterns, double motionFromZ,
                                      const DepthShellMotions* motions) {
  struct Field {
    const cv::Mat* map;
    const char* name;
  };
  std::vector<Field> fields = {{&depth.entryDepth, "entry_depth"}, {&depth.exitDepth, "exit_depth"}};
  if (perspective) {
    fields.push_back({&depth.entryDistance, "entry_distance"});
    fields.push_back({&depth.exitDistance, "exit_distance"});
  }
  // Where the light comes from (lattices: visibility_peak.h), for steps
  // from the view planes and from the entry point.
  if (!depth.peakDepth.empty()) {
    fields.push_back({&depth.peakDepth, "peak_depth"});
    fields.push_back({&depth.peakFromEntry, "peak_from_entry"});
  }
  // SD less its smooth part (a Gaussian of 4 px over the counted pixels):
  // blobs and gradients, whose depth sums would carry the shape of the depth
  // histogram into the spectrum, go; an oscillation of period 6 px or more
  // stays (attenuated by at most 12 % at 6 px, e^{-2 pi^2 4^2 / P^2}).
  const std::optional<DepthShellMotions> own = motions ? std::nullopt : std::optional<DepthShellMotions>(counted);
  const DepthShellMotions& table = motions ? *motions : *own;
  const DepthShellMotions::Shared& mask = smoothingWeight(table, counted);
  const cv::Mat &countedF = mask.countedF, &weight = mask.weight;
  cv::Mat smooth;
  cv::GaussianBlur(sd.mul(countedF), smooth, {0, 0}, 4.0);
  const cv::Mat detail = (sd - smooth / cv::max(weight, 1e-6f)).mul(countedF);
  std::optional<CountedPixels> px;
  DepthShellEvidence best;
  for (const Field& f : fields) {
    DepthShellEvidence e = fieldEvidence(detail, counted, *f.map, dataPatterns, motionFromZ, table, px);
    e.field = f.name;
    if (e.z > best.z || best.field.empty()) best = e;
  }
  best.z = zOfP(std::min(1.0, double(fields.size()) * pOfZ(best.z)));
  return best;
}

}  // namespace vkvr::harness
