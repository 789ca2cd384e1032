#include "line_evidence.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

namespace vkvr::harness {
namespace {

constexpr int kReach = 7;  // reads at t = -7..7: kink and step at offsets -4..4
constexpr int kReads = 2 * kReach + 1;
constexpr std::array<int, 5> kOffsets = {0, kBesideOffsetsPx[0], kBesideOffsetsPx[1], kBesideOffsetsPx[2],
                                         kBesideOffsetsPx[3]};
constexpr int kMaxChannels = 4;
constexpr int kPieceSamples = 16;
constexpr double kTailFactor = 4.0;

// A piece of a line: its sample points' span and, per channel and measure
// (kink, step), the coherent energy at each offset of kOffsets. Its sample
// points are those of the line's block `block` of kPieceSamples.
struct Piece {
  size_t line = 0;
  int block = 0;
  glm::dvec2 first{0.0}, last{0.0};
  int samples = 0;
  std::array<std::array<std::array<float, kOffsets.size()>, 2>, kMaxChannels> energy{};
};

// std::lround inline, for the small coordinates of a line's sample points
// (ties away from zero, as lround: checkerboard lines sit on half pixels).
int roundHalfAway(double x) {
  const int i = int(x);  // towards zero
  const double rest = x - i;
  return rest >= 0.5 ? i + 1 : rest <= -0.5 ? i - 1 : i;
}

// |f(t) - (mean + slope t)| summed over t = -3..3 (f[-3 stride..3 stride]).
double bentness(const float* f, int stride) {
  double mean = 0.0, slope = 0.0;
  for (int t = -3; t <= 3; ++t) mean += f[t * stride], slope += t * double(f[t * stride]);
  mean /= 7.0, slope /= 28.0;
  double out = 0.0;
  for (int t = -3; t <= 3; ++t) out += std::abs(f[t * stride] - mean - slope * t);
  return out;
}

// The pieces of one line, sampled once per pixel of its length.
class LineSampler {
 public:
  LineSampler(const std::vector<cv::Mat>& sd, const cv::Mat& readable, const cv::Mat& counted)
      : channels_(int(sd.size())), size_(readable.size()), counted_(counted) {
    // The channels interleaved, so that a bilinear read of all of them touches
    // four neighbouring runs of memory.
    data_.resize(size_t(size_.area()) * size_t(channels_));
    for (int j = 0; j < size_.height; ++j)
      for (int c = 0; c < channels_; ++c) {
        const float* row = sd[size_t(c)].ptr<float>(j);
        float* out = data_.data() + (size_t(j) * size_t(size_.width)) * size_t(channels_) + size_t(c);
        for (int i = 0; i < size_.width; ++i) out[size_t(i) * size_t(channels_)] = row[i];
      }
    // quad(j, i): the four pixels of a bilinear read in [i, i+1] x [j, j+1] readable.
    quad_ = cv::Mat::zeros(size_, CV_8U);
    for (int j = 0; j + 1 < size_.height; ++j) {
      const uint8_t* r0 = readable.ptr<uint8_t>(j);
      const uint8_t* r1 = readable.ptr<uint8_t>(j + 1);
      uint8_t* q = quad_.ptr<uint8_t>(j);
      for (int i = 0; i + 1 < size_.width; ++i) q[i] = r0[i] && r0[i + 1] && r1[i] && r1[i + 1];
    }
    // deep(j, i): every read within kReach + 2 px of (i, j) is a valid quad,
    // so sample points there skip the checks (most of them, in a large volume).
    cv::Mat distance, padded;
    cv::copyMakeBorder(quad_, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::distanceTransform(padded, distance, cv::DIST_C, 3);
    deep_ = distance(cv::Rect(1, 1, size_.width, size_.height)) > float(kReach + 2);
  }

  void pieces(size_t line, const ImageSegment& segment, int minSamples, std::vector<Piece>& out) const {
    switch (channels_) {
      case 1: return piecesOf<1>(line, segment, minSamples, out);
      case 2: return piecesOf<2>(line, segment, minSamples, out);
      case 3: return piecesOf<3>(line, segment, minSamples, out);
      default: return piecesOf<4>(line, segment, minSamples, out);
    }
  }

  // A piece's bentness (SD's departure from a straight line over the seven
  // reads around an offset, |f - (mean + slope t)| summed over them and over
  // the piece's sample points: the non-linear |SD| in a 7 px band) at
  // kOffsets[0] and kOffsets[beside] into bent[c][0, 1], for the channels c
  // with wanted[c]. Only the pieces that explain |SD| need it, so it is taken
  // after the tests, on the same sample points.
  void bent(const ImageSegment& segment, const Piece& piece, int minSamples, size_t beside,
            const std::array<bool, kMaxChannels>& wanted, std::array<std::array<float, 2>, kMaxChannels>& out) const {
    switch (channels_) {
      case 1: return bentOf<1>(segment, piece, minSamples, beside, wanted, out);
      case 2: return bentOf<2>(segment, piece, minSamples, beside, wanted, out);
      case 3: return bentOf<3>(segment, piece, minSamples, beside, wanted, out);
      default: return bentOf<4>(segment, piece, minSamples, beside, wanted, out);
    }
  }

 private:
  // A line's sample points, one per pixel of its length (sample k at
  // (k + 0.5) / n of the way), first..last those whose rounded position can
  // lie in the image: the others are skipped anyway, and a blob's lines run
  // far beyond its box. Pieces close at multiples of kPieceSamples and hold
  // nothing before the first point inside, so starting later changes nothing.
  struct Walk {
    glm::dvec2 a, along, normal;
    double length = 0.0;
    int n = 0, first = 0, last = -1;
    Walk(const ImageSegment& segment, int minSamples, cv::Size size) : a(segment.a) {
      const glm::dvec2 d = segment.b - segment.a;
      length = glm::length(d);
      n = int(std::floor(length));
      if (n < minSamples) return;
      along = d / length, normal = glm::dvec2(-along.y, along.x);
      double u0 = 0.0, u1 = 1.0;  // p(u) = a + u d, sample k at u = (k + 0.5) / n
      const double lo[2] = {-0.5, -0.5}, hi[2] = {size.width - 0.5, size.height - 0.5};
      for (int axis = 0; axis < 2; ++axis) {
        const double a0 = segment.a[axis], da = d[axis];
        if (da == 0.0) {
          if (a0 < lo[axis] || a0 > hi[axis]) return;
          continue;
        }
        double t0 = (lo[axis] - a0) / da, t1 = (hi[axis] - a0) / da;
        if (t0 > t1) std::swap(t0, t1);
        u0 = std::max(u0, t0), u1 = std::min(u1, t1);
      }
      if (u0 > u1) return;
      first = std::max(0, int(std::floor(u0 * n - 0.5)) - 1);
      last = std::min(n - 1, int(std::ceil(u1 * n - 0.5)) + 1);
    }
    bool empty() const { return last < first; }
  };

  // The channel count C fixed at compile time, the reads laid out
  // f[(t + kReach) * C + c]: a bilinear read of all channels is one short
  // vector operation and the piece's sums one run of memory.
  template <int C>
  void piecesOf(size_t line, const ImageSegment& segment, int minSamples, std::vector<Piece>& out) const {
    const Walk w(segment, minSamples, size_);
    if (w.empty()) return;
    // The reads summed over the piece's sample points: kink and step are
    // linear in the reads, so their sums over the points are the kink and
    // step of these sums, taken once when the piece closes.
    std::array<double, kReads * C> reads{};
    Piece piece;
    piece.line = line;
    const auto close = [&] {
      if (piece.samples >= minSamples) {
        for (int c = 0; c < C; ++c) {
          double across[kReads];
          for (int t = 0; t < kReads; ++t) across[t] = reads[size_t(t * C + c)];
          for (size_t o = 0; o < kOffsets.size(); ++o) {
            const double* centre = across + kReach + kOffsets[o];
            const double sums[2] = {kinkAcross(centre), stepAcross(centre)};
            for (int m = 0; m < 2; ++m)
              piece.energy[size_t(c)][size_t(m)][o] = float(sums[m] * sums[m] / piece.samples);
          }
        }
        out.push_back(piece);
      }
      reads = {};
      piece.samples = 0;
    };
    float f[kReads * C];
    glm::dvec2 p;
    for (int k = w.first; k <= w.last; ++k) {
      if (k % kPieceSamples == 0) close();
      if (!sample<C>(w, k, p, f)) continue;
      if (piece.samples == 0) piece.first = p, piece.block = k / kPieceSamples;
      piece.last = p;
      ++piece.samples;
      for (int r = 0; r < kReads * C; ++r) reads[size_t(r)] += f[r];
    }
    close();
  }

  template <int C>
  void bentOf(const ImageSegment& segment, const Piece& piece, int minSamples, size_t beside,
              const std::array<bool, kMaxChannels>& wanted, std::array<std::array<float, 2>, kMaxChannels>& out) const {
    const Walk w(segment, minSamples, size_);
    std::array<std::array<double, 2>, kMaxChannels> sums{};
    float f[kReads * C];
    glm::dvec2 p;
    const int end = std::min(w.last, (piece.block + 1) * kPieceSamples - 1);
    for (int k = std::max(w.first, piece.block * kPieceSamples); k <= end; ++k) {
      if (!sample<C>(w, k, p, f)) continue;
      for (int c = 0; c < C; ++c)
        if (wanted[size_t(c)])
          for (size_t o = 0; o < 2; ++o)
            sums[size_t(c)][o] += bentness(f + (kReach + kOffsets[o == 0 ? 0 : beside]) * C + c, C);
    }
    for (int c = 0; c < C; ++c)
      for (size_t o = 0; o < 2; ++o) out[size_t(c)][o] = float(sums[size_t(c)][o]);
  }

  // Sample point k of a walk at p, and its reads (t = -kReach..kReach along
  // the normal, every channel) into f; false where it does not count or a
  // read is not valid.
  template <int C>
  bool sample(const Walk& w, int k, glm::dvec2& p, float* f) const {
    p = w.a + ((k + 0.5) * w.length / w.n) * w.along;
    const int ci = roundHalfAway(p.x), cj = roundHalfAway(p.y);
    if (ci < 0 || cj < 0 || ci >= size_.width || cj >= size_.height || !counted_.at<uint8_t>(cj, ci)) return false;
    if (deep_.at<uint8_t>(cj, ci)) {
      for (int t = -kReach; t <= kReach; ++t) readInside<C>(p + double(t) * w.normal, f + (t + kReach) * C);
      return true;
    }
    for (int t = -kReach; t <= kReach; ++t)
      if (!read<C>(p + double(t) * w.normal, f + (t + kReach) * C)) return false;
    return true;
  }

  // Every channel at p into f[0..C); false off the readable pixels. (floor(x)
  // >= 0 is x >= 0, and floor(x) < n is x < n for a whole n.)
  template <int C>
  bool read(const glm::dvec2& p, float* f) const {
    if (!(p.x >= 0.0 && p.y >= 0.0 && p.x < size_.width - 1 && p.y < size_.height - 1)) return false;
    if (!quad_.at<uint8_t>(int(p.y), int(p.x))) return false;
    readInside<C>(p, f);
    return true;
  }

  // The same where the read is known to be valid, so p >= 0: floor is the
  // conversion to int (towards zero), without std::floor's general case.
  template <int C>
  void readInside(const glm::dvec2& p, float* f) const {
    const int i = int(p.x), j = int(p.y);
    const float u = float(p.x - double(i)), v = float(p.y - double(j));
    const float w00 = (1 - u) * (1 - v), w10 = u * (1 - v), w01 = (1 - u) * v, w11 = u * v;
    const size_t stride = size_t(size_.width) * C;
    const float* a = data_.data() + size_t(j) * stride + size_t(i) * C;
    const float* b = a + stride;
    for (int c = 0; c < C; ++c) f[c] = w00 * a[c] + w10 * a[c + C] + w01 * b[c] + w11 * b[c + C];
  }

  int channels_;
  cv::Size size_;
  cv::Mat counted_, quad_, deep_;
  std::vector<float> data_;
};

// Pieces reading the same pixels in the same direction: one unit.
std::vector<size_t> unitsOf(const std::vector<Piece>& pieces, const ImageSegments& lines, size_t& count) {
  std::unordered_map<uint64_t, size_t> unitOf;
  std::vector<size_t> unit(pieces.size());
  for (size_t k = 0; k < pieces.size(); ++k) {
    const Piece& p = pieces[k];
    const glm::dvec2 d = lines[p.line].b - lines[p.line].a, mid = 0.5 * (p.first + p.last);
    double angle = std::atan2(d.y, d.x);
    if (angle < 0.0) angle += std::numbers::pi;
    const uint64_t key = (uint64_t(std::clamp(int(mid.x) / 4, 0, 0xffff)) << 32) |
                         (uint64_t(std::clamp(int(mid.y) / 4, 0, 0xffff)) << 16) |
                         uint64_t(std::min(11, int(angle / (std::numbers::pi / 12))));
    unit[k] = unitOf.emplace(key, unitOf.size()).first->second;
  }
  count = unitOf.size();
  return unit;
}

std::vector<Piece> sampleLines(const LineSampler& sampler, const ImageSegments& lines, const std::vector<size_t>& which,
                               int minSamples) {
  // In chunks, each filling its own list, concatenated in order (reproducible).
  constexpr int kChunks = 32;
  std::vector<std::vector<Piece>> chunkPieces(kChunks);
  cv::parallel_for_(cv::Range(0, kChunks), [&](const cv::Range& range) {
    for (int chunk = range.start; chunk < range.end; ++chunk)
      for (size_t r = which.size() * size_t(chunk) / kChunks; r < which.size() * size_t(chunk + 1) / kChunks; ++r)
        sampler.pieces(which[r], lines[which[r]], minSamples, chunkPieces[size_t(chunk)]);
  });
  std::vector<Piece> pieces;
  for (auto& c : chunkPieces) pieces.insert(pieces.end(), c.begin(), c.end());
  return pieces;
}

// Per channel and measure: the units' on-line energy beyond the beside mean,
// summed over the units above the floor, per sample point.
std::vector<std::array<double, 2>> excessPerSample(const std::vector<Piece>& pieces, const ImageSegments& lines,
                                                   const std::vector<double>& floorPerSample) {
  size_t units = 0;
  const std::vector<size_t> unit = unitsOf(pieces, lines, units);
  std::vector<std::array<double, 2>> out(floorPerSample.size(), {0.0, 0.0});
  std::vector<double> samples(units, 0.0), on(units), beside(units);
  for (size_t k = 0; k < pieces.size(); ++k) samples[unit[k]] += pieces[k].samples;
  for (size_t c = 0; c < floorPerSample.size(); ++c)
    for (int m = 0; m < 2; ++m) {
      std::fill(on.begin(), on.end(), 0.0), std::fill(beside.begin(), beside.end(), 0.0);
      for (size_t k = 0; k < pieces.size(); ++k) {
        const auto& en = pieces[k].energy[c][size_t(m)];
        on[unit[k]] += en[0], beside[unit[k]] += 0.25 * (double(en[1]) + en[2] + en[3] + en[4]);
      }
      double excess = 0.0, n = 0.0;
      for (size_t u = 0; u < units; ++u) {
        n += samples[u];
        if (std::max(on[u], beside[u]) > samples[u] * floorPerSample[c]) excess += on[u] - beside[u];
      }
      out[c][size_t(m)] = n > 0.0 ? excess / n : 0.0;
    }
  return out;
}

// The null's rigid motions: turns of 5 to 20 degrees either way about the
// image centre and shifts of 3 to 15 px in evenly spread directions, from
// additive recurrences (a fixed low-discrepancy sequence: reproducible).
ImageSegments moved(const ImageSegments& lines, const std::vector<size_t>& which, int k, int count, cv::Size size) {
  constexpr double g = 1.32471795724474602596;  // the plastic number
  const double u = std::fmod(0.5 + (k + 1) / g, 1.0), v = std::fmod(0.5 + (k + 1) / (g * g), 1.0);
  const double angle = (k % 2 ? 1.0 : -1.0) * (5.0 + 15.0 * u) * std::numbers::pi / 180.0;
  const double direction = 2.0 * std::numbers::pi * (k + 0.5) / count, shift = 3.0 + 12.0 * v;
  const glm::dvec2 centre(0.5 * size.width, 0.5 * size.height), offset = shift * glm::dvec2(std::cos(direction), std::sin(direction));
  const double c = std::cos(angle), s = std::sin(angle);
  const auto move = [&](const glm::dvec2& p) {
    const glm::dvec2 d = p - centre;
    return centre + glm::dvec2(c * d.x - s * d.y, s * d.x + c * d.y) + offset;
  };
  ImageSegments out(lines.size());
  for (size_t l : which) out[l] = {move(lines[l].a), move(lines[l].b)};
  return out;
}

}  // namespace

std::vector<LineEvidence> lineEvidence(const std::vector<cv::Mat>& sd, const cv::Mat& readable,
                                       const cv::Mat& counted, const ImageSegments& lines,
                                       const LineEvidenceOptions& options) {
  const int channels = int(sd.size());
  CV_Assert(channels >= 1 && channels <= kMaxChannels && readable.type() == CV_8U && counted.type() == CV_8U &&
            counted.size() == readable.size());
  for (const cv::Mat& m : sd) CV_Assert(m.type() == CV_32F && m.size() == readable.size());
  const LineSampler sampler(sd, readable, counted);

  // A pseudo-random subset of the lines where all of them would need more
  // sample points than allowed: one in k, k the smallest that keeps within
  // the limit, chosen by a hash of the line's index (every k-th line would
  // pick the same edge of every vertex of a structured grid, whose edges are
  // listed vertex by vertex).
  int64_t total = 0;
  for (const ImageSegment& s : lines) total += int64_t(glm::length(s.b - s.a));
  const int64_t limit = std::max<int64_t>(1, options.maxSamples);
  const uint64_t keepOneIn = uint64_t(std::max<int64_t>(1, (total + limit - 1) / limit));
  std::vector<size_t> measured;
  for (size_t l = 0; l < lines.size(); ++l) {
    // splitmix64's finaliser
    uint64_t h = uint64_t(l) + 0x9e3779b97f4a7c15ull;
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    h ^= h >> 31;
    if (h % keepOneIn == 0) measured.push_back(l);
  }
  const std::vector<Piece> pieces = sampleLines(sampler, lines, measured, options.minSamples);
  size_t units = 0;
  const std::vector<size_t> unit = unitsOf(pieces, lines, units);

  // The floor's RMS(SD) per channel, over the counted pixels.
  std::vector<double> floorPerSample(size_t(channels), 0.0);
  for (int c = 0; c < channels; ++c) {
    const double n = double(cv::countNonZero(counted));
    const double rms = n > 0 ? cv::norm(sd[size_t(c)], cv::NORM_L2, counted) / std::sqrt(n) : 0.0;
    floorPerSample[size_t(c)] = (options.floor * rms) * (options.floor * rms);
  }
  std::vector<double> unitSamples(units, 0.0), unitPieces(units, 0.0);
  for (size_t k = 0; k < pieces.size(); ++k) unitSamples[unit[k]] += pieces[k].samples, unitPieces[unit[k]] += 1.0;
  std::vector<LineEvidence> result{size_t(channels)};
  std::vector<size_t> lastLine(size_t(channels), SIZE_MAX);
  for (const Piece& p : pieces)
    for (int c = 0; c < channels; ++c) {
      result[size_t(c)].samples += p.samples;
      result[size_t(c)].lines += p.line != lastLine[size_t(c)];
      lastLine[size_t(c)] = p.line;
    }
  // Per channel, the units in the sign test's upper and lower tails.
  std::vector<std::vector<bool>> inPlus(size_t(channels), std::vector<bool>(units, false)), inMinus = inPlus;
  for (int c = 0; c < channels; ++c) {
    LineEvidence& e = result[size_t(c)];
    for (int m = 0; m < 2; ++m) {
      // Unit sums: on-line, the beside offsets' mean, and the unit's own one.
      std::vector<double> on(units, 0.0), beside(units, 0.0), one(units, 0.0);
      for (size_t k = 0; k < pieces.size(); ++k) {
        const auto& en = pieces[k].energy[size_t(c)][size_t(m)];
        on[unit[k]] += en[0];
        beside[unit[k]] += 0.25 * (double(en[1]) + en[2] + en[3] + en[4]);
        one[unit[k]] += en[1 + unit[k] % 4];
      }
      ProfileContrast& pc = m == 0 ? e.kink : e.step;
      // Above the floor: for the score test by E(0) or the beside mean, for the
      // sign test by E(0) or E(b) (symmetric in the two, as the test needs).
      const auto above = [&](size_t u, double other) {
        return std::max(on[u], other) > unitSamples[u] * floorPerSample[size_t(c)];
      };
      double sumOn = 0.0, sumBeside = 0.0, squares = 0.0;
      for (size_t u = 0; u < units; ++u) {
        if (!above(u, beside[u])) continue;
        sumOn += on[u], sumBeside += beside[u];
        squares += (on[u] - beside[u]) * (on[u] - beside[u]);
      }
      if (sumBeside > 0.0) pc.contrast = sumOn / sumBeside - 1.0;
      if (squares > 0.0) pc.z = (sumOn - sumBeside) / std::sqrt(squares);
      std::vector<double> larger;
      for (size_t u = 0; u < units; ++u)
        if (above(u, one[u])) larger.push_back(std::max(on[u], one[u]));
      if (larger.empty()) continue;
      std::nth_element(larger.begin(), larger.begin() + ptrdiff_t(larger.size() / 2), larger.end());
      const double median = larger[larger.size() / 2];
      double plus = 0.0, minus = 0.0;
      for (size_t u = 0; u < units; ++u) {
        if (!above(u, one[u]) || std::max(on[u], one[u]) <= median) continue;
        if (on[u] > kTailFactor * one[u]) ++plus, inPlus[size_t(c)][u] = true;
        if (one[u] > kTailFactor * on[u]) ++minus, inMinus[size_t(c)][u] = true;
      }
      if (plus + minus > 0.0) pc.sparseZ = (plus - minus) / std::sqrt(plus + minus);
    }
  }
  // The bentness on and beside the pieces of the tails' units, for the
  // channels whose tails they are in.
  std::vector<std::array<std::array<float, 2>, kMaxChannels>> bent(pieces.size());
  cv::parallel_for_(cv::Range(0, int(pieces.size())), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) {
      const size_t u = unit[size_t(k)];
      std::array<bool, kMaxChannels> wanted{};
      bool any = false;
      for (int c = 0; c < channels; ++c) any |= wanted[size_t(c)] = inPlus[size_t(c)][u] || inMinus[size_t(c)][u];
      if (any)
        sampler.bent(lines[pieces[size_t(k)].line], pieces[size_t(k)], options.minSamples, 1 + u % 4, wanted,
                     bent[size_t(k)]);
    }
  });
  for (int c = 0; c < channels; ++c) {
    LineEvidence& e = result[size_t(c)];
    // |SD| explained: the non-linear |SD| in the 7 px band along each unit
    // where SD kinks or steps on its lines (either measure's upper tail) less
    // the same at its beside offset, per copy of the line in the unit; less
    // the same the other way round over the lower tail, which is what
    // choosing the units by their tail puts there by chance.
    std::vector<double> bentOn(units, 0.0), bentBeside(units, 0.0);
    for (size_t k = 0; k < pieces.size(); ++k) {
      bentOn[unit[k]] += bent[k][size_t(c)][0];
      bentBeside[unit[k]] += bent[k][size_t(c)][1];
    }
    const std::vector<bool> &plus = inPlus[size_t(c)], &minus = inMinus[size_t(c)];
    for (size_t u = 0; u < units; ++u) {
      if (plus[u]) e.explained += (bentOn[u] - bentBeside[u]) / unitPieces[u];
      if (minus[u]) e.explained -= (bentBeside[u] - bentOn[u]) / unitPieces[u];
    }
    for (size_t k = 0; k < pieces.size(); ++k)
      if (plus[unit[k]]) e.plus.push_back({pieces[k].first, pieces[k].last});
  }
  // Few lines (a coarse mesh, one iso-contour): the units cap the two tests
  // above at about sqrt(units), however clear the structure on each line. So
  // also the magnitude: the excess per sample point on the lines against the
  // same for the lines moved by kMotions rigid motions (the null of lines
  // that SD ignores), as a z of that null's mean and spread.
  int64_t measuredSamples = 0;
  for (const Piece& p : pieces) measuredSamples += p.samples;
  if (measuredSamples > 0 && measuredSamples <= options.motionSamples) {
    constexpr int kMotions = 32;
    const std::vector<std::array<double, 2>> actual = excessPerSample(pieces, lines, floorPerSample);
    std::vector<std::vector<std::array<double, 2>>> null;
    for (int k = 0; k < kMotions; ++k) {
      const ImageSegments movedLines = moved(lines, measured, k, kMotions, readable.size());
      null.push_back(excessPerSample(sampleLines(sampler, movedLines, measured, options.minSamples), movedLines,
                                     floorPerSample));
    }
    for (int c = 0; c < channels; ++c)
      for (int m = 0; m < 2; ++m) {
        double mean = 0.0, squares = 0.0;
        for (const auto& x : null) mean += x[size_t(c)][size_t(m)];
        mean /= kMotions;
        for (const auto& x : null) squares += (x[size_t(c)][size_t(m)] - mean) * (x[size_t(c)][size_t(m)] - mean);
        const double spread = std::sqrt(squares / (kMotions - 1));
        ProfileContrast& pc = m == 0 ? result[size_t(c)].kink : result[size_t(c)].step;
        if (!(spread > 0.0)) continue;
        // A Student t with kMotions - 1 degrees of freedom (the spread is
        // estimated from the motions), as a normal deviate (Wallace 1959).
        const double t = (actual[size_t(c)][size_t(m)] - mean) / spread, dof = kMotions - 1;
        pc.motionZ = t * (1.0 - 1.0 / (4.0 * dof)) / std::sqrt(1.0 + t * t / (2.0 * dof));
      }
  }
  return result;
}

}  // namespace vkvr::harness
