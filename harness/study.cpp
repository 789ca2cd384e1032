#include "study.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <sstream>
#include <tuple>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "comparison_run.h"
#include "exact/exact_integrator.h"
#include "image/image.h"
#include "json_output.h"
#include "output_files.h"
#include "mesh/tet_mesh.h"
#include "report.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "vk/pt/approximations.h"
#include "vk/pt/pt_renderer.h"
#include "vk/raymarch/approximations.h"
#include "vk/raymarch/raymarch_renderer.h"

namespace vkvr::harness {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A bar chart of one metric over the variants of one sweep (log scale when
// the values span more than two decades, since approximations differ by
// orders of magnitude).
cv::Mat plotBars(const std::string& title, const std::vector<std::string>& labels, const std::vector<double>& values,
                 const std::vector<std::string>& notes) {
  const int w = 100 + 90 * int(labels.size()), h = 300, left = 70, top = 40, bottom = 60;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  double vmax = 0, vminPos = 0;
  for (double v : values) {
    vmax = std::max(vmax, std::abs(v));
    if (std::abs(v) > 0) vminPos = vminPos == 0 ? std::abs(v) : std::min(vminPos, std::abs(v));
  }
  const bool logScale = vminPos > 0 && vmax / vminPos > 100;
  const double lo = logScale ? std::log10(vminPos) - 0.5 : 0, hi = logScale ? std::log10(vmax) + 0.1 : vmax * 1.1;
  auto y = [&](double v) {
    const double t = logScale ? (std::abs(v) > 0 ? (std::log10(std::abs(v)) - lo) / (hi - lo) : 0) : std::abs(v) / (hi > 0 ? hi : 1);
    return int(h - bottom - t * (h - top - bottom));
  };
  cv::putText(img, title + (logScale ? " (log scale)" : ""), {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
  cv::line(img, {left, top}, {left, h - bottom}, {0, 0, 0});
  cv::line(img, {left, h - bottom}, {w - 10, h - bottom}, {0, 0, 0});
  for (size_t i = 0; i < labels.size(); ++i) {
    const int x0 = left + 15 + 90 * int(i), x1 = x0 + 60;
    const cv::Scalar colour = values[i] < 0 ? cv::Scalar(60, 60, 220) : cv::Scalar(200, 120, 40);
    cv::rectangle(img, {x0, y(values[i])}, {x1, h - bottom}, colour, cv::FILLED);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", values[i]);
    cv::putText(img, buf, {x0, y(values[i]) - 4}, cv::FONT_HERSHEY_SIMPLEX, 0.38, {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(img, labels[i].substr(0, 12), {x0 - 5, h - bottom + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
    if (i < notes.size())
      cv::putText(img, notes[i].substr(0, 12), {x0 - 5, h - bottom + 36}, cv::FONT_HERSHEY_SIMPLEX, 0.38, {90, 90, 90}, 1, cv::LINE_AA);
  }
  return img;
}

void writePng(const fs::path& file, const cv::Mat& img) {
  writeAtomically(file, [&](const fs::path& tmp) {
    if (!cv::imwrite(tmp.string(), img)) throw InputError(file.string(), "", "cannot write PNG");
  });
}

// A study's variants: the spec's Vulkan method (the ray marcher where the
// spec's renderer.method is raymarch, else projected tetrahedra), one renderer
// for all of them.
class VariantRenderer {
 public:
  VariantRenderer(const std::string& method, const std::string& device) : raymarching_(method == "raymarch") {
    if (raymarching_) raymarch_.emplace(device);
    else pt_.emplace(device);
  }
  static void check(const std::string& method, const std::map<std::string, std::string>& settings,
                    const std::string& source) {
    if (method == "raymarch") raymarch::parseApproximations(settings, source);
    else pt::parseApproximations(settings, source);
  }
  const char* method() const { return raymarching_ ? "raymarch" : "pt"; }
  const char* what() const { return raymarching_ ? "ray marcher" : "projected-tetrahedra renderer"; }
  struct Frame {
    ImageRGBA image;
    std::string header;  // kRendererAttribute
    double ms;           // the whole frame
  };
  Frame render(const Spec& variant, const std::vector<Volume>& volumes, const std::string& label) {
    if (raymarching_) {
      const auto settings = raymarch::parseApproximations(variant.renderer.approximations, label);
      raymarch::RaymarchResult r = raymarch_->render(variant, volumes, settings);
      return {std::move(r.image), raymarch::rendererAttribute(settings, raymarch_->deviceName(), VKVR_VERSION, r.stats),
              r.stats.totalMs};
    }
    const auto settings = pt::parseApproximations(variant.renderer.approximations, label);
    pt::PtResult r = pt_->render(variant, volumes, settings);
    return {std::move(r.image), pt::rendererAttribute(settings, pt_->deviceName(), VKVR_VERSION, r.stats),
            r.stats.totalMs};
  }

 private:
  bool raymarching_;
  std::optional<pt::PtRenderer> pt_;
  std::optional<raymarch::RaymarchRenderer> raymarch_;
};

}  // namespace

Sweep parseSweep(const std::string& text, const std::string& method) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("", "--sweep " + text, "expected KEY=v1,v2,...");
  Sweep s{text.substr(0, eq), {}};
  std::stringstream values(text.substr(eq + 1));
  for (std::string v; std::getline(values, v, ',');)
    if (!v.empty()) s.values.push_back(v);
  // Every value must be a valid setting before anything renders. Fixed-step
  // keys of the ray marcher are checked with a fixed step (the spec gives it),
  // and shading with a voxel gradient.
  for (const std::string& v : s.values) {
    std::map<std::string, std::string> setting = {{s.key, v}};
    if (method == "raymarch" && s.key != "step") setting.emplace("step", "1vox");
    if (method == "raymarch" && s.key == "jitter_tile") setting.emplace("jitter", "blue");
    if (method == "raymarch" && s.key == "shading") setting.emplace("gradient", "central");  // per_voxel needs one
    VariantRenderer::check(method, setting, "--sweep");
  }
  return s;
}

std::vector<StudyRow> runStudy(const fs::path& specFile, const StudyOptions& options, const fs::path& outDir) {
  const Spec spec = loadSpec(specFile);
  if (options.sweeps.empty()) throw InputError("", "--sweep", "at least one sweep is needed");
  if (options.frames < kMinStudyFrames)
    throw InputError("", "--frames", "at least " + std::to_string(kMinStudyFrames) + " timed frames per variant, got " +
                                         std::to_string(options.frames));
  // The variants start from the spec's settings (all exact when it gives none).
  VariantRenderer::check(spec.renderer.method, spec.renderer.approximations, specFile.string());
  // surface_step says where a ray stops in front of an opaque object: its variants need one.
  for (const Sweep& s : options.sweeps)
    if (s.key == "surface_step" && spec.objects.empty())
      throw InputError(specFile.string(), "/objects",
                       "--sweep surface_step varies where the ray marcher stops in front of opaque objects, and this "
                       "spec has none");
  fs::create_directories(outDir / "variants");
  checkWritable(outDir / "index.html");
  const BenchmarkScene scene = loadBenchmarkScene(spec);
  const std::vector<Volume>& volumes = scene.volumes;
  auto note = [&](const std::string& line) {
    if (options.progress) std::fprintf(stderr, "study: %s\n", line.c_str());
  };

  // The benchmark.
  Spec exactSpec = spec;
  exactSpec.renderer.method = "exact";
  exactSpec.renderer.approximations.clear();
  ExactOptions exactOptions;
  exactOptions.threads = options.threads;
  ExactStats exactStats;
  note("exact benchmark");
  const ImageRGBA benchmark = renderExact(exactSpec, volumes, exactOptions, &exactStats);
  const fs::path benchmarkFile = outDir / "benchmark.exr";
  writeExr(benchmarkFile, benchmark,
           {{kSpecAttribute, toJsonString(exactSpec)},
            {kRendererAttribute, json{{"method", "exact"}, {"seconds", exactStats.seconds}}.dump()}});
  writePngPreview(outDir / "benchmark.png", benchmark);
  const LoadedImage loadedBenchmark = loadImage(benchmarkFile);

  VariantRenderer renderer(spec.renderer.method, options.device);
  std::vector<StudyRow> rows;
  for (const Sweep& sweep : options.sweeps) {
    for (const std::string& value : sweep.values) {
      StudyRow row;
      row.key = sweep.key;
      row.value = value;
      row.label = sweep.key + "=" + value;
      Spec variant = spec;
      variant.renderer.method = renderer.method();
      variant.renderer.approximations[sweep.key] = value;
      note(row.label);
      // Warm: the first frame (pipeline creation, shader compilation) apart, then the median of the others.
      const auto renderStart = Clock::now();
      const VariantRenderer::Frame result = renderer.render(variant, volumes, row.label);
      row.firstFrameMs = result.ms;
      if (options.onFrame) options.onFrame({row.label, false, row.firstFrameMs});
      std::vector<double> timed;
      for (int f = 0; f < options.frames; ++f) {
        timed.push_back(renderer.render(variant, volumes, row.label).ms);
        if (options.onFrame) options.onFrame({row.label, true, timed.back()});
      }
      std::nth_element(timed.begin(), timed.begin() + timed.size() / 2, timed.end());
      row.frameMs = timed[timed.size() / 2];
      row.renderMs = msSince(renderStart);
      const std::string name = slug(sweep.key) + "_" + slug(value);
      const fs::path dir = outDir / "variants" / name;
      fs::create_directories(dir);
      auto outputStart = Clock::now();
      writeExr(dir / "image.exr", result.image, {{kSpecAttribute, toJsonString(variant)}, {kRendererAttribute, result.header}});
      writePngPreview(dir / "image.png", result.image);
      row.outputMs = msSince(outputStart);
      const auto compareStart = Clock::now();
      const ComparisonRun run = runComparison(loadImage(dir / "image.exr"), loadedBenchmark, {}, &scene);
      row.compareMs = msSince(compareStart);
      outputStart = Clock::now();
      writeRunReport(dir / "report", run);
      writeText(dir / "compare.json", run.json.dump(2) + "\n");
      row.outputMs += msSince(outputStart);
      row.combined = run.json["channels"]["combined"];
      row.dominant = row.combined.value("dominant", "");
      const json& label = row.combined["structured"]["alignment"];
      row.alignment = label.is_object() ? label.value("label", "") : "";
      row.report = "variants/" + name + "/report/index.html";
      rows.push_back(std::move(row));
    }
  }

  // Table.
  std::string csv = "key,value,first_frame_ms,frame_ms,rms,max,M_noise,M_bias,M_bias_overall,M_struc,dominant,alignment\n";
  json table = json::array();
  for (const StudyRow& r : rows) {
    const json& c = r.combined;
    const double rms = c["aggregate"]["rms"], mx = c["aggregate"]["max"], noise = c["noise"]["M_noise"],
                 bias = c["bias"]["M_bias"], biasAll = c["bias"]["M_bias_overall"], struc = c["structured"]["M_struc"];
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s,%s,%.3f,%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%s\n", csvField(r.key).c_str(),
                  csvField(r.value).c_str(), r.firstFrameMs, r.frameMs, rms, mx, noise, bias, biasAll, struc,
                  r.dominant.c_str(), r.alignment.c_str());
    csv += buf;
    table.push_back({{"key", r.key}, {"value", r.value}, {"first_frame_ms", r.firstFrameMs}, {"frame_ms", r.frameMs},
                     {"render_ms", r.renderMs}, {"compare_ms", r.compareMs}, {"output_ms", r.outputMs},
                     {"rms", rms}, {"max", mx},
                     {"M_noise", noise}, {"M_bias", bias}, {"M_bias_overall", biasAll}, {"M_struc", struc},
                     {"dominant", r.dominant}, {"alignment", r.alignment}, {"report", r.report}});
  }
  writeText(outDir / "table.csv", csv);
  writeText(outDir / "table.json",
            json{{"spec", fs::absolute(specFile).string()}, {"benchmark_seconds", exactStats.seconds},
                 {"base_approximations", spec.renderer.approximations},
                 {"timed_frames", options.frames},
                 {"frame_ms", "median of the timed frames, each the whole frame, after one untimed first frame"},
                 {"first_frame_ms", "the first frame, which includes creating the variant's pipelines and the "
                                    "driver's shader compilation at their first draw"},
                 {"render_ms", "wall time of all the variant's frames, the first included"},
                 {"compare_ms", "the harness's comparison of the variant with the benchmark, alignment stage included"},
                 {"output_ms", "writing the variant's image, its preview, report and compare.json"},
                 {"variants", table}}
                    .dump(2) + "\n");

  std::string base;
  for (const auto& [key, value] : spec.renderer.approximations) base += (base.empty() ? "" : ", ") + key + "=" + value;
  // Plots: per sweep, each metric against the swept value.
  std::string html =
      "<!doctype html><html><head><meta charset=\"utf-8\"><title>vkvr study</title><style>"
      "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #ccc;"
      "padding:3px 8px;text-align:right}img{margin:4px;vertical-align:top}</style></head><body>"
      "<h1>Approximation study: " + specFile.filename().string() + "</h1>"
      "<p>Each variant is the " + std::string(renderer.what()) + " with one setting changed from " +
      (base.empty() ? std::string("the all-exact default") : "the spec's settings (" + base + ")") +
      ", compared by the harness with the exact benchmark (combined channel). M_noise: the sum of "
      "the isolated, pixel-to-pixel part of the difference; M_bias_overall: the median shift times the "
      "number of pixels; M_struc: the sum of the coherent remainder (shapes, bands, edges). The alignment "
      "says where the structured difference lies.</p><p>Frame times: <b>frame ms</b> is the warm frame, the "
      "median of " + std::to_string(options.frames) + " frames rendered after a first, untimed one; <b>first "
      "frame ms</b> is that first frame, which also creates the variant's pipelines and pays for the driver's "
      "shader compilation at their first draw (on a CPU driver such as lavapipe, most of it). Compare "
      "variants' speed by frame ms.</p><p><img src=\"benchmark.png\" width=256> benchmark "
      "(exact integrator)</p>";
  for (const Sweep& sweep : options.sweeps) {
    std::vector<std::string> labels, notes;
    std::vector<double> noise, bias, struc, frame, first;
    for (const StudyRow& r : rows)
      if (r.key == sweep.key) {
        labels.push_back(r.value);
        notes.push_back(r.alignment.empty() ? r.dominant : r.alignment);
        noise.push_back(r.combined["noise"]["M_noise"]);
        bias.push_back(r.combined["bias"]["M_bias_overall"]);
        struc.push_back(r.combined["structured"]["M_struc"]);
        frame.push_back(r.frameMs);
        first.push_back(r.firstFrameMs);
      }
    html += "<h2>" + sweep.key + "</h2><p>";
    for (auto [metric, values, title] :
         {std::tuple{"M_noise", &noise, "M_noise"}, {"M_bias_overall", &bias, "M_bias_overall"},
          {"M_struc", &struc, "M_struc"}, {"frame_ms", &frame, "warm frame ms (median)"},
          {"first_frame_ms", &first, "first frame ms (with compilation)"}}) {
      const std::string png = "plot_" + slug(sweep.key) + "_" + metric + ".png";
      writePng(outDir / png, plotBars(sweep.key + ": " + title, labels, *values, notes));
      html += "<img src=\"" + png + "\">";
    }
    html += "</p><p>";
    for (const StudyRow& r : rows)
      if (r.key == sweep.key)
        html += "<a href=\"" + r.report + "\"><img src=\"variants/" + slug(r.key) + "_" + slug(r.value) +
                "/image.png\" width=160 title=\"" + r.label + "\"></a>";
    html += "</p>";
  }
  html += "<h2>Table</h2><table><tr><th>setting</th><th>frame ms (warm, median of " + std::to_string(options.frames) +
          ")</th><th>first frame ms (with compilation)</th><th>rms</th><th>max</th><th>M_noise</th>"
          "<th>M_bias_overall</th><th>M_struc</th><th>dominant</th><th>alignment</th><th>report</th></tr>";
  for (const json& t : table) {
    char buf[640];
    std::snprintf(buf, sizeof buf,
                  "<tr><td>%s=%s</td><td>%.1f</td><td>%.1f</td><td>%.3g</td><td>%.3g</td><td>%.3g</td><td>%.3g</td>"
                  "<td>%.3g</td><td>%s</td><td>%s</td><td><a href=\"%s\">report</a></td></tr>",
                  t["key"].get<std::string>().c_str(), t["value"].get<std::string>().c_str(), t["frame_ms"].get<double>(),
                  t["first_frame_ms"].get<double>(),
                  t["rms"].get<double>(), t["max"].get<double>(), t["M_noise"].get<double>(),
                  t["M_bias_overall"].get<double>(), t["M_struc"].get<double>(), t["dominant"].get<std::string>().c_str(),
                  t["alignment"].get<std::string>().c_str(), t["report"].get<std::string>().c_str());
    html += buf;
  }
  html += "</table><p>Table as <a href=\"table.csv\">CSV</a> and <a href=\"table.json\">JSON</a>.</p></body></html>\n";
  writeText(outDir / "index.html", html);
  return rows;
}

}  // namespace vkvr::harness
