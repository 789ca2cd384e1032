// Helpers of the lattice reader tests: running a writer script of
// tests/mesh/writers (independent writers: pynrrd, nibabel, VTK) with the test
// venv's python, and comparing what a vkvr reader made of a file with what
// the writer was given. A missing venv or writer package fails the test,
// naming scripts/setup.sh: these tests are not optional.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "mesh/regular_grid.h"

namespace vkvr::test {

struct WriterRun {
  std::string error;  // empty when the script ran and wrote its manifest
  std::filesystem::path dir;
  nlohmann::json manifest;
};

// Runs tests/mesh/writers/SCRIPT DIR ARGS once per process (later calls get
// the same run) into a fresh temporary DIR.
inline const WriterRun& runWriter(const std::string& script, const std::string& args = "") {
  // The runs' folders go when the process ends.
  static struct Runs : std::map<std::string, WriterRun> {
    ~Runs() {
      std::error_code ec;
      for (const auto& [key, run] : *this) std::filesystem::remove_all(run.dir, ec);
    }
  } runs;
  const std::string key = script + " " + args;
  if (const auto it = runs.find(key); it != runs.end()) return it->second;
  WriterRun& run = runs[key];
  run.dir = std::filesystem::temp_directory_path() /
            ("vkvr_writer_" + std::to_string(::getpid()) + "_" + std::filesystem::path(script).stem().string() + "_" +
             std::to_string(runs.size()));
  std::filesystem::remove_all(run.dir);
  std::filesystem::create_directories(run.dir);
  const std::string python = VKVR_TEST_PYTHON;
  if (!std::filesystem::exists(python)) {
    run.error = "no test venv python at " + python + ": run 'bash scripts/setup.sh' (it installs the pinned "
                "pynrrd and nibabel of scripts/test-requirements.txt)";
    return run;
  }
  const std::string cmd = python + " " + std::string(VKVR_SOURCE_DIR) + "/tests/mesh/writers/" + script + " " +
                          run.dir.string() + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string output;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) output.append(buf, n);
  const int status = pclose(p);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    run.error = cmd + " failed (status " + std::to_string(status) + "):\n" + output;
    return run;
  }
  if (std::filesystem::exists(run.dir / "manifest.json"))
    run.manifest = nlohmann::json::parse(std::ifstream(run.dir / "manifest.json"));
  return run;
}

// Sample (i, j, k) of the grid at positions[i + nx (j + ny k)] (the writer's
// physical coordinates), to 1e-12 of the grid's size: the reader composes the
// same affine map in another order, so the last bits may differ.
inline void expectPositions(const RegularGrid& g, const nlohmann::json& positions, const std::string& what) {
  ASSERT_EQ(positions.size(), size_t(g.pointCount())) << what;
  double scale = 1.0;
  for (const auto& p : positions)
    for (int c = 0; c < 3; ++c) scale = std::max(scale, std::abs(p[size_t(c)].get<double>()));
  size_t n = 0, bad = 0;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i, ++n) {
        const glm::dvec3 p = g.point(i, j, k);
        for (int c = 0; c < 3; ++c)
          if (!(std::abs(p[c] - positions[n][size_t(c)].get<double>()) <= 1e-12 * scale) && bad++ < 3)
            ADD_FAILURE() << what << ": sample (" << i << ", " << j << ", " << k << ") coordinate " << c << " is "
                          << p[c] << ", the writer put it at " << positions[n][size_t(c)].get<double>();
      }
}

// Every value exactly as the writer was given it (JSON keeps them exact).
inline void expectValues(const std::vector<double>& got, const nlohmann::json& expected, const std::string& what) {
  ASSERT_EQ(got.size(), expected.size()) << what;
  size_t bad = 0;
  for (size_t i = 0; i < got.size(); ++i)
    if (got[i] != expected[i].get<double>() && bad++ < 3)
      ADD_FAILURE() << what << ": value " << i << " is " << got[i] << ", written " << expected[i].dump();
}

// A lattice as its writer described it in the manifest entry f: dimensions,
// positions, and either one field "scalar" of f's values and type (NRRD,
// NIfTI) or, where f lists "arrays", those (VTK XML).
inline void expectAsWritten(const RegularGrid& g, const nlohmann::json& f) {
  const std::string name = f["path"];
  EXPECT_EQ(g.dims, (std::array<int, 3>{f["dims"][0], f["dims"][1], f["dims"][2]})) << name;
  expectPositions(g, f["positions"], name);
  if (!f.contains("arrays")) {
    EXPECT_EQ(g.sampleType, f["type"].get<std::string>()) << name;
    ASSERT_EQ(g.fields.size(), 1u) << name;
    EXPECT_EQ(g.fields[0].name, "scalar") << name;
    EXPECT_EQ(g.fields[0].sampleType, f["type"].get<std::string>()) << name;
    expectValues(g.fields[0].values, f["values"], name);
    return;
  }
  ASSERT_EQ(g.fields.size(), f["arrays"].size()) << name;
  for (size_t k = 0; k < g.fields.size(); ++k) {
    const auto& a = f["arrays"][k];
    const MeshField& field = g.fields[k];
    EXPECT_EQ(field.name, a["name"].get<std::string>()) << name;
    EXPECT_EQ(field.location, a["location"] == "vertex" ? FieldLocation::Vertex : FieldLocation::Cell) << name;
    EXPECT_EQ(field.components, a["components"].get<int>()) << name;
    EXPECT_EQ(field.sampleType, a["type"].get<std::string>()) << name;
    expectValues(field.values, a["values"], name + " " + field.name);
  }
  EXPECT_EQ(g.sampleType, f["arrays"][0]["type"].get<std::string>()) << name;
}

// The float64 samples a writer script dumped (little-endian, as x86 stores them).
inline std::vector<double> readDoubles(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  std::vector<double> v(size_t(in.tellg()) / sizeof(double));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
  return v;
}

}  // namespace vkvr::test
