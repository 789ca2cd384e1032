#include "batch.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "image_loading.h"
#include "output_files.h"
#include "util/error.h"

namespace vkvr::harness {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool isImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".exr" || ext == ".png" || ext == ".tif" || ext == ".tiff";
}

std::map<std::string, fs::path> imagesIn(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(folder.string(), "", "no such folder");
  std::map<std::string, fs::path> images;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.is_regular_file(ec) && isImageFile(entry.path())) images[entry.path().filename().string()] = entry.path();
  if (ec) throw InputError(folder.string(), "", "cannot list the folder: " + ec.message());
  return images;
}

// The combined channel's headline numbers, as the summary shows them.
struct Headline {
  double rms = 0, max = 0, noise = 0, bias = 0, struc = 0;
  std::string dominant, alignment;
};

Headline headline(const json& result) {
  const json& c = result.at("channels").at("combined");
  const json& alignment = c.at("structured").at("alignment");
  return {c.at("aggregate").at("rms"),   c.at("aggregate").at("max"),     c.at("noise").at("M_noise"),
          c.at("bias").at("M_bias"),     c.at("structured").at("M_struc"), c.at("dominant"),
          alignment.is_object() ? alignment.value("label", "") : ""};
}

std::string exceededGates(const PairOutcome& o) {
  std::string s;
  for (const GateResult& g : o.gates)
    if (g.exceeded) s += (s.empty() ? "" : "; ") + g.path;
  return s;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

const char* toString(PairStatus status) {
  switch (status) {
    case PairStatus::Ok: return "ok";
    case PairStatus::Exceeded: return "exceeded";
    case PairStatus::Error: return "error";
  }
  return "";
}

std::vector<ImagePair> pairsFromFolders(const fs::path& folderA, const fs::path& folderB) {
  const auto a = imagesIn(folderA), b = imagesIn(folderB);
  std::vector<std::string> names;
  for (const auto& [name, path] : a) names.push_back(name);
  for (const auto& [name, path] : b)
    if (!a.count(name)) names.push_back(name);
  std::sort(names.begin(), names.end());
  if (names.empty())
    throw InputError(folderA.string(), "", "no images (.exr, .png, .tif) in it or in " + folderB.string());
  std::vector<ImagePair> pairs;
  for (const std::string& name : names) {
    ImagePair p{name, a.count(name) ? a.at(name) : fs::path(), b.count(name) ? b.at(name) : fs::path(), ""};
    if (p.a.empty()) p.error = "only in " + folderB.string() + " (no " + (folderA / name).string() + ")";
    if (p.b.empty()) p.error = "only in " + folderA.string() + " (no " + (folderB / name).string() + ")";
    pairs.push_back(std::move(p));
  }
  return pairs;
}

std::vector<ImagePair> pairsFromList(const fs::path& listFile) {
  std::ifstream in(listFile);
  if (!in) throw InputError(listFile.string(), "", "cannot open the list of pairs");
  const fs::path base = listFile.parent_path();
  std::vector<ImagePair> pairs;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::string a, b, extra;
    if (!(fields >> a)) continue;
    if (!(fields >> b) || (fields >> extra))
      throw InputError(listFile.string(), "line " + std::to_string(number),
                       "expected two image paths, A (under test) and B (benchmark)");
    auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? fs::path(p) : base / p; };
    pairs.push_back({a, resolve(a), resolve(b), ""});
  }
  if (pairs.empty()) throw InputError(listFile.string(), "", "no pairs listed (expected lines \"A B\")");
  return pairs;
}

std::vector<PairOutcome> compareBatch(const std::vector<ImagePair>& pairs, const BatchOptions& options) {
  std::vector<PairOutcome> outcomes;
  for (size_t i = 0; i < pairs.size(); ++i) {
    PairOutcome o;
    o.pair = pairs[i];
    std::optional<ComparisonRun> run;
    if (!o.pair.error.empty()) {
      o.status = PairStatus::Error;
      o.error = o.pair.error;
    } else {
      try {
        run = runComparison(loadImage(o.pair.a), loadImage(o.pair.b), options.compare, options.scene);
      } catch (const InputError& e) {
        o.status = PairStatus::Error;
        o.error = e.what();
      }
    }
    if (run) {
      o.result = run->json;
      o.gates = evaluateGates(run->json, options.gates);  // a bad key stops the batch
      const bool exceeded = std::any_of(o.gates.begin(), o.gates.end(), [](const GateResult& g) { return g.exceeded; });
      o.status = exceeded ? PairStatus::Exceeded : PairStatus::Ok;
      if (!options.reportDir.empty()) {
        char index[32];
        std::snprintf(index, sizeof index, "%03zu_", i + 1);
        o.report = "pairs/" + std::string(index) + slug(fs::path(o.pair.name).stem().string());
        fs::create_directories(options.reportDir / "pairs");
        writeRunReport(options.reportDir / o.report, *run);
        o.report += "/index.html";
      }
    }
    if (options.progress) options.progress(i, pairs.size(), o);
    outcomes.push_back(std::move(o));
  }
  if (!options.reportDir.empty()) {
    writeText(options.reportDir / "summary.json", summaryJson(outcomes).dump(2) + "\n");
    writeText(options.reportDir / "summary.csv", summaryCsv(outcomes));
    writeText(options.reportDir / "index.html", summaryHtml(outcomes));
  }
  return outcomes;
}

json summaryJson(const std::vector<PairOutcome>& outcomes) {
  json pairs = json::array();
  std::map<std::string, int> counts = {{"ok", 0}, {"exceeded", 0}, {"error", 0}};
  for (const PairOutcome& o : outcomes) {
    json gates = json::array();
    for (const GateResult& g : o.gates)
      gates.push_back({{"path", g.path}, {"value", g.value}, {"limit", g.limit}, {"exceeded", g.exceeded}});
    ++counts[toString(o.status)];
    pairs.push_back({{"name", o.pair.name},
                     {"a", o.pair.a.string()},
                     {"b", o.pair.b.string()},
                     {"status", toString(o.status)},
                     {"error", o.error.empty() ? json() : json(o.error)},
                     {"gates", gates},
                     {"report", o.report.empty() ? json() : json(o.report)},
                     {"result", o.result}});
  }
  return {{"pairs", pairs}, {"counts", counts}, {"exit_status", batchExitStatus(outcomes)}};
}

std::string summaryCsv(const std::vector<PairOutcome>& outcomes) {
  std::string csv =
      "name,status,a,b,nonbackground_pixels,rms,max,M_noise,M_bias,M_struc,dominant,alignment,exceeded,error,report\n";
  for (const PairOutcome& o : outcomes) {
    std::string metrics = ",,,,,,,,";
    if (!o.result.is_null()) {
      const Headline h = headline(o.result);
      metrics = std::to_string(o.result.at("nonbackground_pixels").get<size_t>()) + "," + number(h.rms) + "," +
                number(h.max) + "," + number(h.noise) + "," + number(h.bias) + "," + number(h.struc) + "," +
                h.dominant + "," + csvField(h.alignment);
    }
    csv += csvField(o.pair.name) + "," + toString(o.status) + "," + csvField(o.pair.a.string()) + "," +
           csvField(o.pair.b.string()) + "," + metrics + "," + csvField(exceededGates(o)) + "," + csvField(o.error) +
           "," + csvField(o.report) + "\n";
  }
  return csv;
}

std::string summaryHtml(const std::vector<PairOutcome>& outcomes) {
  const json summary = summaryJson(outcomes);
  const json& counts = summary["counts"];
  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>harness compare: summary</title><style>"
      "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #ccc;"
      "padding:3px 8px;text-align:left}td.n{text-align:right;font-family:monospace}tr.exceeded td{background:#fee}"
      "tr.error td{background:#fdd}</style></head><body>\n<h1>harness compare: " +
      std::to_string(outcomes.size()) + " pairs</h1>\n<p>" + std::to_string(counts["ok"].get<int>()) + " ok, " +
      std::to_string(counts["exceeded"].get<int>()) + " with a gate exceeded, " +
      std::to_string(counts["error"].get<int>()) + " not compared; exit status " +
      std::to_string(summary["exit_status"].get<int>()) +
      ". Metrics of the combined channel (the per-pixel mean of R, G and B); each pair's report has the rest. "
      "As <a href=\"summary.csv\">CSV</a> and <a href=\"summary.json\">JSON</a>.</p>\n<table><tr><th>pair</th>"
      "<th>status</th><th>non-background</th><th>rms</th><th>max</th><th>M_noise</th><th>M_bias</th><th>M_struc</th>"
      "<th>dominant</th><th>alignment</th><th>exceeded / error</th></tr>\n";
  for (const PairOutcome& o : outcomes) {
    const std::string name = o.report.empty() ? htmlEscape(o.pair.name)
                                              : "<a href=\"" + htmlEscape(o.report) + "\">" + htmlEscape(o.pair.name) + "</a>";
    html += "<tr class=\"" + std::string(toString(o.status)) + "\"><td>" + name + "</td><td>" + toString(o.status) + "</td>";
    if (o.result.is_null()) {
      html += "<td colspan=8></td>";
    } else {
      const Headline h = headline(o.result);
      html += "<td class=n>" + std::to_string(o.result.at("nonbackground_pixels").get<size_t>()) + "</td>";
      for (double v : {h.rms, h.max, h.noise, h.bias, h.struc}) html += "<td class=n>" + number(v) + "</td>";
      html += "<td>" + htmlEscape(h.dominant) + "</td><td>" + htmlEscape(h.alignment) + "</td>";
    }
    html += "<td>" + htmlEscape(o.error.empty() ? exceededGates(o) : o.error) + "</td></tr>\n";
  }
  return html + "</table>\n</body></html>\n";
}

int batchExitStatus(const std::vector<PairOutcome>& outcomes) {
  bool exceeded = false;
  for (const PairOutcome& o : outcomes) {
    if (o.status == PairStatus::Error) return kExitInputError;
    exceeded |= o.status == PairStatus::Exceeded;
  }
  return exceeded ? kExitThresholdExceeded : kExitOk;
}

}  // namespace vkvr::harness
