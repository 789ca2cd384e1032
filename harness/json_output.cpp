#include "json_output.h"

#include <cmath>

namespace vkvr::harness {

namespace {
using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(); }

json histogramJson(const Histogram& h) {
  return {{"lo", h.lo}, {"hi", h.hi}, {"counts", h.counts}};
}

json blobsJson(const std::vector<BlobLevel>& levels) {
  json out = json::array();
  for (const BlobLevel& l : levels) {
    json regions = json::array();
    for (const BlobRegion& r : l.regions)
      regions.push_back({{"pixels", r.pixels},
                         {"bbox", {r.bbox.x, r.bbox.y, r.bbox.width, r.bbox.height}},
                         {"centroid", {r.centroid.x, r.centroid.y}},
                         {"peak", r.peak}});
    out.push_back({{"threshold", l.threshold}, {"count", l.count}, {"regions", regions}});
  }
  return out;
}

json channelJson(const ChannelAnalysis& c) {
  const NoiseDistribution& nd = c.noiseDistribution;
  json tiles = json::array();
  for (int y = 0; y < c.noiseTiles.meanAbs.rows; ++y) {
    json row = json::array();
    for (int x = 0; x < c.noiseTiles.meanAbs.cols; ++x) row.push_back(number(c.noiseTiles.meanAbs.at<double>(y, x)));
    tiles.push_back(row);
  }
  return {
      {"aggregate", toJson(c.aggregate)},
      {"difference_histogram", histogramJson(c.differenceHistogram)},
      {"noise",
       {{"M_noise", c.M_noise},
        {"snr", c.snr ? number(*c.snr) : json()},
        {"distribution",
         {{"mean", nd.mean},
          {"std", nd.std},
          {"skewness", nd.skewness},
          {"excess_kurtosis", nd.excess_kurtosis},
          {"ks_normal", nd.ks_normal},
          {"ks_uniform", nd.ks_uniform},
          {"histogram", histogramJson(nd.histogram)}}},
        {"tiles", {{"grid", c.noiseTiles.tiles}, {"mean_abs", tiles}, {"variation", c.noiseTiles.variation}}}}},
      {"bias",
       {{"M_bias", c.bias.M_bias},
        {"M_bias_overall", c.bias.M_bias_overall},
        {"M_bias2", c.bias.M_bias2},
        {"median_a_denoised", c.bias.median_a_denoised},
        {"median_b", c.bias.median_b},
        {"nf_histogram", histogramJson(c.nfHistogram)}}},
      {"structured",
       {{"M_struc", c.structured.M_struc},
        {"rms", c.structured.rms},
        {"mean", c.structured.mean},
        {"blobs", blobsJson(c.blobs)},
        {"alignment", json::object()}}},
      {"dominant", c.verdict.dominant},
      {"shares", {{"noise", c.verdict.noise}, {"bias", c.verdict.bias}, {"structured", c.verdict.structured}}},
  };
}
}  // namespace

json toJson(const AggregateMetrics& m) {
  return {{"sum", m.sum},       {"max", m.max},           {"mean", m.mean},   {"midmean", m.midmean},
          {"geomean", m.geomean}, {"zero_pixels", m.zero_pixels}, {"median", m.median}, {"rms", m.rms},
          {"std", m.std},       {"variance", m.variance}};
}

json toJson(const Comparison& c) {
  json channels = json::object();
  for (const ChannelAnalysis& ch : c.channels) channels[ch.name] = channelJson(ch);
  json diffs = json::array();
  for (const ParameterDifference& d : c.specDiff.differences)
    diffs.push_back({{"key", d.key}, {"a", d.a}, {"b", d.b}});
  json background = c.options.background
                        ? json{{"type", c.options.background->type == BackgroundType::Solid ? "solid" : "checkerboard"},
                               {"color", {c.options.background->color.x, c.options.background->color.y,
                                          c.options.background->color.z}}}
                        : json{{"type", "solid"}, {"color", {0, 0, 0}}};
  return {
      {"image_a", c.fileA},
      {"image_b", c.fileB},
      {"width", c.size.width},
      {"height", c.size.height},
      {"nonbackground_pixels", c.nonbackgroundPixels},
      {"options",
       {{"filters", toString(c.options.cascade)},
        {"thresholds", c.options.thresholds},
        {"min_blob_pixels", c.options.minBlobPixels},
        {"background", background},
        {"background_tolerance", c.options.backgroundTolerance}}},
      {"channels", channels},
      {"color", {{"l2", toJson(c.l2)}, {"linf", toJson(c.linf)}, {"delta_e", toJson(c.deltaE)}}},
      {"spec_diff",
       {{"a_has_spec", c.specDiff.a_has_spec}, {"b_has_spec", c.specDiff.b_has_spec}, {"differences", diffs}}},
  };
}

}  // namespace vkvr::harness
