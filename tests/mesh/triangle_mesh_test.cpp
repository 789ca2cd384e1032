// The surface readers (mesh/triangle_mesh.h) on files written by VTK's own
// writers (tests/data/surface/make_samples.py: vtkSphereSource through
// vtkPLYWriter, vtkSTLWriter, vtkOBJWriter; OFF and NOFF by hand), against
// what VTK held (sphere.json): every triangle's corners in order, to float32
// precision where the format stores float32, and the vertex normals where
// the file has them. Then bad input: every file cut short at many places is
// refused naming the file and a line or byte; a few damaged files name what
// was expected.
#include "mesh/triangle_mesh.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "util/error.h"

namespace vkvr {
namespace {

const std::string kDir = std::string(VKVR_TEST_DATA) + "/surface/";

nlohmann::json sphere() {
  std::ifstream in(kDir + "sphere.json");
  return nlohmann::json::parse(in);
}

struct Case {
  std::string file, format;
  double tolerance;  // float32 storage: 1e-7 relative of a unit sphere
  bool normals;
};

class SurfaceReaders : public testing::TestWithParam<Case> {};

TEST_P(SurfaceReaders, ReadWhatVtkWrote) {
  const Case& c = GetParam();
  const nlohmann::json want = sphere();
  const TriangleMesh m = readSurface(kDir + c.file, c.format);
  ASSERT_EQ(m.triangles.size(), want["triangles"].size());
  EXPECT_EQ(m.points.size(), want["points"].size());  // STL's repeated vertices merged
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (size_t k = 0; k < 3; ++k) {
      const auto& w = want["points"][want["triangles"][t][k].get<size_t>()];
      const glm::dvec3 p = m.points[size_t(m.triangles[t][k])];
      for (int a = 0; a < 3; ++a) {
        ASSERT_NEAR(p[a], w[size_t(a)].get<double>(), c.tolerance) << c.file << " triangle " << t;
      }
      if (!c.normals) continue;
      const auto& n = want["normals"][want["triangles"][t][k].get<size_t>()];
      for (int a = 0; a < 3; ++a) {
        ASSERT_NEAR(m.cornerNormals[t][k][a], n[size_t(a)].get<double>(), c.tolerance);
      }
    }
  EXPECT_EQ(m.cornerNormals.empty(), !c.normals) << m.normalsMissing;
  if (!c.normals) {
    EXPECT_FALSE(m.normalsMissing.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(Vtk, SurfaceReaders,
                         testing::Values(Case{"sphere.off", "off", 1e-15, false},
                                         Case{"sphere_normals.off", "off", 1e-15, true},
                                         Case{"sphere_ascii.ply", "ply", 1e-7, false},
                                         Case{"sphere_le.ply", "ply", 1e-7, false},
                                         Case{"sphere_be.ply", "ply", 1e-7, false},
                                         Case{"sphere.obj", "obj", 1e-7, true},
                                         Case{"sphere_ascii.stl", "stl", 1e-6, false},
                                         Case{"sphere_binary.stl", "stl", 1e-7, false}),
                         [](const testing::TestParamInfo<Case>& info) {
                           std::string s = info.param.file;
                           for (char& ch : s)
                             if (ch == '.') ch = '_';
                           return s;
                         });

std::string contents(const std::string& file) {
  std::ifstream in(kDir + file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message of reading text as file.format, or "" when it reads.
std::string errorOf(const std::string& text, const std::string& format, const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / name;
  {
    std::ofstream out(p, std::ios::binary);
    out << text;
  }
  try {
    readSurface(p, format);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

TEST_P(SurfaceReaders, TruncatedFilesAreRefusedNamingThePlace) {
  const Case& c = GetParam();
  const std::string full = contents(c.file);
  const std::string name = "vkvr_cut_" + c.file;
  int refused = 0, cuts = 0;
  for (size_t cut = 1; cut < full.size(); cut += std::max<size_t>(1, full.size() / 60)) {
    // A cut at a line end of a text file may leave a shorter valid file
    // only where the format has no counts (OBJ); the others must refuse.
    const std::string what = errorOf(full.substr(0, cut), c.format, name);
    ++cuts;
    if (what.empty()) {
      EXPECT_EQ(c.format, "obj") << c.file << " cut at " << cut << " was read";
      continue;
    }
    ++refused;
    EXPECT_NE(what.find(name), std::string::npos) << what;
    EXPECT_TRUE(what.find("line") != std::string::npos || what.find("byte") != std::string::npos) << what;
  }
  std::filesystem::remove(std::filesystem::temp_directory_path() / name);
  EXPECT_GT(refused, cuts / 2);
}

TEST(SurfaceReaders, DamagedFilesNameWhatWasExpected) {
  auto expectError = [](const std::string& text, const std::string& format, const std::string& part) {
    const std::string what = errorOf(text, format, "vkvr_damaged." + format);
    EXPECT_NE(what.find(part), std::string::npos) << "got: " << what;
  };
  expectError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "off", "out of range");
  expectError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 nan\n3 0 1 2\n", "off", "non-finite");
  expectError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "off", "at least 3");
  expectError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "obj", "refers to none");
  expectError("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "obj", "no faces");
  expectError("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n", "stl", "vertex");
}

}  // namespace
}  // namespace vkvr
