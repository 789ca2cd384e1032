// Helpers for the reliability tests: a scratch folder, a small valid spec over
// tests/data/mesh/mixed.vtk, and running the vkvr CLI with captured output.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace vkvr::test {

namespace fs = std::filesystem;

struct CliResult {
  int status;  // exit status, or -signal when killed by a signal
  std::string out;
};

// Runs `env VKVR_CLI args` through the shell, stdout and stderr together.
inline CliResult runVkvr(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " " + std::string(VKVR_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("popen failed");
  CliResult r{0, {}};
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? -WTERMSIG(st) : -1000;
  return r;
}

inline std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

inline void writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// A message names the file and a position in it ("line 12", "byte 40", a JSON path).
inline void expectLocatedError(const CliResult& r, const fs::path& file) {
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(file.string()), std::string::npos) << "file not named in: " << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"((line|byte|offset|column|position) [0-9]+|: /[a-z_/0-9]+:)")))
      << "no position in: " << r.out;
}

// A scratch folder per test, removed afterwards.
class Scratch : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("vkvr-rel-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  fs::path path(const std::string& name) const { return dir_ / name; }

  // A valid spec over mixed.vtk (field s in [0, 6], bounds x [0,2] y [-0.5,1] z [0,1.5]).
  static nlohmann::json smallSpec(const fs::path& mesh = fs::path(VKVR_TEST_DATA) / "mesh/mixed.vtk",
                                  int size = 32) {
    nlohmann::json spec = nlohmann::json::parse(R"({
      "spec_version": 1,
      "dataset": {"grids": [{"path": "", "format": "vtk", "field": "s"}]},
      "transfer_function": {"color_model": "rgb", "points": [
        {"s": 0, "color": [0.1, 0.2, 0.9], "extinction": 0.5},
        {"s": 3, "color": [0.9, 0.8, 0.2], "extinction": 2.0},
        {"s": 6, "color": [0.9, 0.1, 0.1], "extinction": 1.0}]},
      "view": {"projection": "orthographic", "eye": [1.0, 0.25, 10.0], "look_at": [1.0, 0.25, 0.75],
               "up": [0, 1, 0], "window": {"left": -1.3, "right": 1.3, "bottom": -1.3, "top": 1.3},
               "near": 1.0, "far": 20.0},
      "optical_model": {"model": "absorption_emission", "glow": "williams_max"},
      "image": {"width": 32, "height": 32}
    })");
    spec["dataset"]["grids"][0]["path"] = mesh.string();
    spec["image"] = {{"width", size}, {"height", size}};
    return spec;
  }

  fs::path writeSpec(const std::string& name, const nlohmann::json& spec) const {
    const fs::path p = path(name);
    writeBytes(p, spec.dump(2));
    return p;
  }

 public:
  fs::path dir_;
};

}  // namespace vkvr::test
