// Helpers shared by the mesh tests: mesh volume, an independent face count,
// reading a test file, expecting an InputError with a located message.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "mesh/tet_mesh.h"
#include "util/error.h"

namespace vkvr::test {

inline double meshVolume(const TetMesh& m) {
  double v = 0;
  for (const auto& t : m.tets)
    v += signedVolume(m.points[size_t(t[0])], m.points[size_t(t[1])], m.points[size_t(t[2])], m.points[size_t(t[3])]);
  return v;
}

inline double minTetVolume(const TetMesh& m) {
  double v = INFINITY;
  for (const auto& t : m.tets)
    v = std::min(v, signedVolume(m.points[size_t(t[0])], m.points[size_t(t[1])], m.points[size_t(t[2])],
                                 m.points[size_t(t[3])]));
  return v;
}

// Sorted face triple -> number of tets having it: a plain std::map count,
// independent of buildTopology's bucketing.
inline std::map<std::array<int32_t, 3>, int> faceCounts(const TetMesh& m) {
  std::map<std::array<int32_t, 3>, int> count;
  for (const auto& t : m.tets)
    for (int k = 0; k < 4; ++k) {
      std::array<int32_t, 3> f;
      for (int i = 0, j = 0; i < 4; ++i)
        if (i != k) f[size_t(j++)] = t[size_t(i)];
      std::sort(f.begin(), f.end());
      ++count[f];
    }
  return count;
}

inline int64_t facesSeen(const TetMesh& m, int times) {
  int64_t n = 0;
  for (const auto& [f, c] : faceCounts(m)) n += c == times;
  return n;
}

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::filesystem::path writeTemp(const std::string& name, const std::string& contents) {
  const auto dir = std::filesystem::temp_directory_path() / ("vkvr_mesh_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p, std::ios::binary) << contents;
  return p;
}

inline std::filesystem::path sharedData(const std::string& rel) { return std::filesystem::path(VKVR_SHARED_DATA) / rel; }
inline std::filesystem::path testData(const std::string& rel) { return std::filesystem::path(VKVR_TEST_DATA) / rel; }

// Runs f, expects an InputError whose message names file and contains every
// one of parts; returns the message.
inline std::string expectInputError(const std::function<void()>& f, const std::string& file,
                                    std::initializer_list<std::string> parts) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    return msg;
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

}  // namespace vkvr::test
