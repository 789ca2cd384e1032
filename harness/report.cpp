#include "report.h"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "difference.h"
#include "output_files.h"
#include "report_viewer.h"
#include "util/error.h"

namespace vkvr::harness {

namespace fs = std::filesystem;

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// The static pictures, each a PNG embedded in the page as a data: URI.
class Pictures {
 public:
  void save(const std::string& name, const cv::Mat& image) {
    std::vector<uchar> png;
    if (!cv::imencode(".png", image, png)) throw InputError(name, "", "cannot encode report picture");
    uris_[name] = "data:image/png;base64," + base64(std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  }
  std::string img(const std::string& name, const std::string& caption) const {
    return "<figure><img src=\"" + uris_.at(name) + "\" alt=\"" + htmlEscape(caption) + "\"><figcaption>" + htmlEscape(caption) +
           "</figcaption></figure>\n";
  }

 private:
  std::map<std::string, std::string> uris_;
};

cv::Mat preview(const cv::Mat& r, const cv::Mat& g, const cv::Mat& b) {
  cv::Mat bgr, out;
  cv::merge(std::vector<cv::Mat>{b, g, r}, bgr);
  bgr.convertTo(out, CV_8UC3, 255.0);
  return out;
}

// The structured-difference display with blob bounding boxes, one colour per threshold.
cv::Mat blobOverlay(const ChannelAnalysis& c) {
  cv::Mat gray = displayScaled(c.SD), out;
  cv::cvtColor(gray, out, cv::COLOR_GRAY2BGR);
  const cv::Scalar colours[] = {{255, 200, 0}, {0, 200, 0}, {0, 200, 255}, {0, 0, 255}, {255, 0, 255}};
  for (size_t i = 0; i < c.blobs.size(); ++i)
    for (const BlobRegion& r : c.blobs[i].regions)
      cv::rectangle(out, r.bbox, colours[i % 5], 1);
  return out;
}

cv::Mat tileMap(const NoiseTiles& t, cv::Size size) {
  double mx = 0;
  for (int y = 0; y < t.meanAbs.rows; ++y)
    for (int x = 0; x < t.meanAbs.cols; ++x)
      if (std::isfinite(t.meanAbs.at<double>(y, x))) mx = std::max(mx, t.meanAbs.at<double>(y, x));
  cv::Mat small(t.meanAbs.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < t.meanAbs.rows; ++y)
    for (int x = 0; x < t.meanAbs.cols; ++x) {
      const double v = t.meanAbs.at<double>(y, x);
      small.at<uchar>(y, x) = std::isfinite(v) && mx > 0 ? uchar(std::lround(255 * v / mx)) : 0;
    }
  cv::Mat big, coloured;
  cv::resize(small, big, cv::Size(std::min(size.width, 256), std::min(size.height, 256)), 0, 0, cv::INTER_NEAREST);
  cv::applyColorMap(big, coloured, cv::COLORMAP_INFERNO);
  return coloured;
}

// One sentence per metric, for a reader who has not read the paper.
const std::vector<std::pair<std::string, std::string>> kExplanations = {
    {"sum", "Total of the absolute pixel differences over the non-background pixels."},
    {"max", "The largest absolute difference of any single pixel."},
    {"mean", "The average absolute difference per non-background pixel."},
    {"midmean", "The average after ignoring the quarter smallest and the quarter largest differences, so a few outliers cannot sway it."},
    {"geomean", "The geometric mean of the non-zero absolute differences (identical pixels are left out, else one would make it zero)."},
    {"median", "Half of the pixels differ by less than this, half by more."},
    {"rms", "Root-mean-square difference: the usual single-number image error, which weighs large differences more."},
    {"std", "How widely the absolute differences spread around their mean."},
    {"variance", "The square of the standard deviation."},
    {"M_noise", "Total size of the uncorrelated, pixel-to-pixel speckle that an edge-preserving smoothing filter removes; the eye tolerates it well."},
    {"snr", "Signal-to-noise ratio: the benchmark's total brightness divided by M_noise; large means the noise is negligible."},
    {"ks_normal", "How far the noise values are from a bell curve (0 = exactly normal); large values hint that blurred edges, not noise, were removed."},
    {"ks_uniform", "How far the noise values are from an even spread between two limits (0 = exactly uniform)."},
    {"M_bias", "How much brighter (positive) or darker (negative) the tested image is overall: median of the denoised A minus median of B."},
    {"M_bias_overall", "M_bias times the number of pixels, so that it can be compared with the other totals."},
    {"M_bias2", "The most common value of the smoothed difference, a second estimate of the overall brightness shift."},
    {"M_struc", "Total size of what remains after noise and bias are removed: coherent shapes (blobs, edges, halos) that can mislead a scientist."},
    {"blobs", "Connected regions of the structured difference above each threshold: their number, size and place."},
    {"dominant", "Which of the three kinds of difference is the largest share of the total."},
};

std::string metricRow(const std::string& name, double value) {
  std::string why;
  for (const auto& [k, v] : kExplanations)
    if (k == name) why = v;
  return "<tr><td>" + htmlEscape(name) + "</td><td>" + num(value) + "</td><td>" + htmlEscape(why) + "</td></tr>\n";
}

std::string aggregateTable(const AggregateMetrics& m) {
  return "<table><tr><th>metric</th><th>value</th><th>meaning</th></tr>\n" + metricRow("sum", m.sum) +
         metricRow("max", m.max) + metricRow("mean", m.mean) + metricRow("midmean", m.midmean) +
         metricRow("geomean", m.geomean) + metricRow("median", m.median) + metricRow("rms", m.rms) +
         metricRow("std", m.std) + metricRow("variance", m.variance) + "</table>\n";
}

}  // namespace

cv::Mat plotHistogram(const Histogram& h, const std::string& title, double normalMean, double normalStd) {
  const int W = 480, H = 240, left = 10, right = 10, top = 24, bottom = 30;
  cv::Mat out(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  size_t peak = 1;
  size_t total = 0;
  for (size_t c : h.counts) peak = std::max(peak, c), total += c;
  const int bins = int(h.counts.size());
  const double bw = double(W - left - right) / std::max(bins, 1);
  for (int i = 0; i < bins; ++i) {
    const int hgt = int(std::lround(double(h.counts[size_t(i)]) / double(peak) * (H - top - bottom)));
    cv::rectangle(out, cv::Point(left + int(i * bw), H - bottom - hgt), cv::Point(left + int((i + 1) * bw) - 1, H - bottom),
                  cv::Scalar(180, 120, 40), cv::FILLED);
  }
  if (normalStd > 0 && total > 0) {
    std::vector<cv::Point> curve;
    for (int px = 0; px <= W - left - right; ++px) {
      const double x = h.lo + (h.hi - h.lo) * px / double(W - left - right);
      const double density = std::exp(-0.5 * std::pow((x - normalMean) / normalStd, 2)) /
                             (normalStd * std::sqrt(2 * M_PI));
      const double count = density * double(total) * h.binWidth();
      curve.emplace_back(left + px, H - bottom - int(std::lround(count / double(peak) * (H - top - bottom))));
    }
    cv::polylines(out, curve, false, cv::Scalar(0, 0, 220), 1, cv::LINE_AA);
  }
  cv::line(out, {left, H - bottom}, {W - right, H - bottom}, cv::Scalar(0, 0, 0));
  cv::putText(out, title, {left, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(out, num(h.lo), {left, H - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(out, num(h.hi), {W - right - 70, H - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return out;
}

void writeReport(const fs::path& dir, const Comparison& c, const nlohmann::json& json,
                 const std::array<cv::Mat, 4>& alignmentOverlays, const std::vector<ReportOverlay>& overlays) {
  fs::path parent = dir.parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) throw InputError(dir.string(), "", "report's parent folder does not exist");
  std::random_device rd;
  const fs::path tmp = parent / (dir.filename().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                                 std::to_string(rd() % 1000000));
  try {
    fs::create_directories(tmp);
    const auto& ca = c.channels;
    Pictures pictures;
    pictures.save("A.png", preview(ca[0].a, ca[1].a, ca[2].a));
    pictures.save("B.png", preview(ca[0].b, ca[1].b, ca[2].b));
    pictures.save("mask.png", c.mask);
    std::ostringstream body;
    body << "<h1>harness compare</h1>\n<p>A (under test): <code>" << htmlEscape(c.fileA)
         << "</code><br>B (benchmark): <code>" << htmlEscape(c.fileB) << "</code><br>" << c.size.width << "×"
         << c.size.height << " pixels, " << c.nonbackgroundPixels
         << " non-background (pixels equal to the background in both images count nowhere). Noise filters: <code>"
         << htmlEscape(toString(c.options.cascade)) << "</code>.</p>\n"
         << "<p>The difference D = A − B is split into three kinds (Williams &amp; Uselton 1996): "
            "<b>noise</b> X (speckle removed by an edge-preserving filter, giving the noise-filtered difference NF), "
            "<b>bias</b> (an overall brightness shift) and <b>structured difference</b> SD = NF − M_bias "
            "(coherent shapes that change what the picture says).</p>\n"
         << "<div class=row>" << pictures.img("A.png", "A") << pictures.img("B.png", "B")
         << pictures.img("mask.png", "non-background mask") << "</div>\n"
         << viewerHtml(c, json, overlays)
         << "<noscript><p>The interactive viewer needs JavaScript; every picture below is static.</p></noscript>\n";

    body << "<h2>Summary</h2>\n<table><tr><th>channel</th><th>rms</th><th>M_noise</th><th>M_bias</th>"
            "<th>M_bias_overall</th><th>M_struc</th><th>dominant</th><th>shares noise / bias / structured</th></tr>\n";
    for (const auto& ch : ca)
      body << "<tr><td>" << ch.name << "</td><td>" << num(ch.aggregate.rms) << "</td><td>" << num(ch.M_noise)
           << "</td><td>" << num(ch.bias.M_bias) << "</td><td>" << num(ch.bias.M_bias_overall) << "</td><td>"
           << num(ch.structured.M_struc) << "</td><td><b>" << ch.verdict.dominant << "</b></td><td>"
           << num(ch.verdict.noise) << " / " << num(ch.verdict.bias) << " / " << num(ch.verdict.structured)
           << "</td></tr>\n";
    body << "</table>\n<p>" << htmlEscape([] {
      for (const auto& [k, v] : kExplanations)
        if (k == "dominant") return v;
      return std::string();
    }()) << " \"combined\" is the per-pixel mean of R, G and B.</p>\n";

    body << "<h2>Parameters that differ</h2>\n";
    if (!c.specDiff.a_has_spec || !c.specDiff.b_has_spec)
      body << "<p>" << (c.specDiff.a_has_spec ? "" : "A ") << (c.specDiff.b_has_spec ? "" : "B ")
           << "carries no vkvr.spec attribute, so differences cannot all be traced to parameters.</p>\n";
    if (c.specDiff.differences.empty()) {
      body << "<p>No differing parameters.</p>\n";
    } else {
      body << "<table><tr><th>parameter</th><th>A</th><th>B</th></tr>\n";
      for (const auto& d : c.specDiff.differences)
        body << "<tr><td><code>" << htmlEscape(d.key) << "</code></td><td>" << htmlEscape(d.a.dump()) << "</td><td>"
             << htmlEscape(d.b.dump()) << "</td></tr>\n";
      body << "</table>\n";
    }

    body << "<h2>Colour norms</h2>\n<p>Per-pixel distance between the RGB colours of A and B.</p>\n"
         << "<h3>L2 (Euclidean)</h3>" << aggregateTable(c.l2) << "<h3>L∞ (largest channel)</h3>"
         << aggregateTable(c.linf) << "<h3>CIELAB ΔE (perceptual; about 2.3 is just noticeable)</h3>"
         << aggregateTable(c.deltaE);

    for (const auto& ch : ca) {
      const std::string p = ch.name + "_";
      const cv::Mat& overlay = alignmentOverlays[size_t(&ch - ca.data())];
      if (!overlay.empty()) pictures.save(p + "alignment.png", overlay);
      pictures.save(p + "diff_abs.png", displayAbsolute(ch.D));
      pictures.save(p + "diff_clamped.png", displayClamped(ch.D));
      pictures.save(p + "diff_scaled.png", displayScaled(ch.D));
      pictures.save(p + "diff_signed.png", displaySigned(ch.D));
      pictures.save(p + "nf.png", displayScaled(ch.NF));
      pictures.save(p + "noise.png", displayScaled(ch.X));
      pictures.save(p + "structured.png", displayScaled(ch.SD));
      pictures.save(p + "blobs.png", blobOverlay(ch));
      pictures.save(p + "noise_tiles.png", tileMap(ch.noiseTiles, c.size));
      pictures.save(p + "hist_diff.png", plotHistogram(ch.differenceHistogram, ch.name + ": D = A - B"));
      pictures.save(p + "hist_noise.png",
           plotHistogram(ch.noiseDistribution.histogram, ch.name + ": noise X (red: normal fit)",
                         ch.noiseDistribution.mean, ch.noiseDistribution.std));
      pictures.save(p + "hist_nf.png", plotHistogram(ch.nfHistogram, ch.name + ": noise-filtered NF (mode = M_bias2)"));

      const auto& nd = ch.noiseDistribution;
      body << "<h2>Channel " << ch.name << ": dominant " << ch.verdict.dominant << "</h2>\n"
           << "<h3>Aggregate difference D</h3>\n<div class=row>" << pictures.img(p + "diff_abs.png", "(a) |D|")
           << pictures.img(p + "diff_clamped.png", "(b) D clamped to ±0.5, + 0.5")
           << pictures.img(p + "diff_scaled.png", "(c) D / 0.5 + 0.5 (grey = no difference)")
           << pictures.img(p + "diff_signed.png", "(d) red: A brighter, blue: A darker") << pictures.img(p + "hist_diff.png", "histogram of D")
           << "</div>\n"
           << aggregateTable(ch.aggregate) << "<h3>Noise</h3>\n<div class=row>"
           << pictures.img(p + "noise.png", "noise X = D − NF") << pictures.img(p + "nf.png", "noise-filtered NF")
           << pictures.img(p + "hist_noise.png", "histogram of X") << pictures.img(p + "noise_tiles.png", "where the noise lies (mean |X| per tile)")
           << "</div>\n<table><tr><th>metric</th><th>value</th><th>meaning</th></tr>\n"
           << metricRow("M_noise", ch.M_noise) << metricRow("snr", ch.snr ? *ch.snr : NAN)
           << metricRow("ks_normal", nd.ks_normal) << metricRow("ks_uniform", nd.ks_uniform)
           << "<tr><td>excess kurtosis</td><td>" << num(nd.excess_kurtosis)
           << "</td><td>0 for normal noise, −1.2 for uniform noise; large positive values mean spikes or edges.</td></tr>\n"
           << "<tr><td>tile variation</td><td>" << num(ch.noiseTiles.variation)
           << "</td><td>Near 0 when the noise is spread evenly over the picture, large when it is concentrated.</td></tr>\n"
           << "</table>\n<h3>Bias</h3>\n<div class=row>" << pictures.img(p + "hist_nf.png", "histogram of NF") << "</div>\n"
           << "<table><tr><th>metric</th><th>value</th><th>meaning</th></tr>\n" << metricRow("M_bias", ch.bias.M_bias)
           << metricRow("M_bias_overall", ch.bias.M_bias_overall) << metricRow("M_bias2", ch.bias.M_bias2)
           << "</table>\n<h3>Structured difference</h3>\n<div class=row>"
           << pictures.img(p + "structured.png", "SD = NF − M_bias") << pictures.img(p + "blobs.png", "blobs (boxes, colour per threshold)")
           << (overlay.empty() ? std::string()
                               : pictures.img(p + "alignment.png",
                                     "|SD| with projected mesh edges (green) and TF-breakpoint contours (magenta); "
                                     "alignment: " + json["channels"][ch.name]["structured"]["alignment"].value("label", "")))
           << "</div>\n<table><tr><th>metric</th><th>value</th><th>meaning</th></tr>\n"
           << metricRow("M_struc", ch.structured.M_struc)
           << "<tr><td>rms / mean |SD|</td><td>" << num(ch.structured.rms) << " / " << num(ch.structured.mean)
           << "</td><td>The structured difference per pixel.</td></tr>\n</table>\n"
           << "<p>" << htmlEscape(kExplanations[17].second) << "</p>\n<table><tr><th>threshold</th><th>blobs</th>"
              "<th>largest (pixels, bbox x y w h, peak)</th></tr>\n";
      for (const auto& level : ch.blobs) {
        body << "<tr><td>" << num(level.threshold) << "</td><td>" << level.count << "</td><td>";
        for (size_t i = 0; i < std::min<size_t>(level.regions.size(), 5); ++i) {
          const auto& r = level.regions[i];
          body << r.pixels << " px @ " << r.bbox.x << " " << r.bbox.y << " " << r.bbox.width << " "
               << r.bbox.height << ", peak " << num(r.peak) << "; ";
        }
        body << "</td></tr>\n";
      }
      body << "</table>\n";
    }
    body << "<h2>Raw results</h2>\n<p>The same numbers as the JSON output: <a href=\"result.json\">result.json</a>.</p>\n";
    {
      std::ofstream js(tmp / "result.json");
      js << json.dump(2) << '\n';
      std::ofstream out(tmp / "index.html");
      out << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>harness compare</title>\n<style>"
             "body{font-family:sans-serif;max-width:1400px;margin:auto}table{border-collapse:collapse;margin:8px 0}"
             "td,th{border:1px solid #ccc;padding:3px 6px;text-align:left;vertical-align:top}"
             ".row{display:flex;flex-wrap:wrap;gap:8px}figure{margin:0}img{max-width:280px;image-rendering:pixelated}"
             "figcaption{font-size:80%}</style></head><body>\n"
          << body.str() << "</body></html>\n";
      if (!out || !js) throw InputError((tmp / "index.html").string(), "", "cannot write report");
    }
    fs::remove_all(dir, ec);
    fs::rename(tmp, dir);
  } catch (const InputError&) {
    fs::remove_all(tmp, ec);
    throw;
  } catch (const std::exception& e) {
    fs::remove_all(tmp, ec);
    throw InputError(dir.string(), "", std::string("cannot write report: ") + e.what());
  }
}

}  // namespace vkvr::harness
