// Every input the fuzzers found a bug with (tests/data/regressions/, named
// <reader>_<what>.<ext>) is fed to its reader again: it must be refused with
// an InputError naming the file, never crash, hang or throw anything else.
#include <algorithm>

#include "image/image.h"
#include "mesh/readers.h"
#include "reliability/reliability_util.h"
#include "spec/spec.h"
#include "util/error.h"

namespace vkvr::test {
namespace {

const fs::path kRegressions = fs::path(VKVR_TEST_DATA) / "regressions";

// Reads one regression input with the reader its name starts with.
void readWithItsReader(const fs::path& file) {
  const std::string name = file.filename().string();
  auto is = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
  if (is("vtk_legacy_")) (void)readVtkLegacy(file);
  else if (is("vtu_")) (void)readVtu(file);
  else if (is("vti_")) (void)readVti(file);
  else if (is("vtr_")) (void)readVtr(file);
  else if (is("nrrd_")) (void)readNrrd(file);
  else if (is("nifti_")) (void)readNifti(file);
  else if (is("slc_")) (void)readSlc(file);
  else if (is("off_")) (void)readOff(file);
  else if (is("ucd_")) (void)readUcd(file);
  else if (is("plot3d_grid_")) (void)readPlot3d(file, {}, {});
  else if (is("plot3d_solution_")) (void)readPlot3d(fs::path(VKVR_TEST_DATA) / "plot3d/single_be_f64.xyz", file, {});
  else if (is("spec_")) (void)toJsonString(loadSpec(file));
  else if (is("exr_")) (void)readExr(file);
  else FAIL() << name << ": no reader for this name prefix";
}

std::vector<std::string> regressionFiles() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kRegressions))
    if (e.is_regular_file() && e.path().filename() != "README.md") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class Regression : public ::testing::TestWithParam<std::string> {};

TEST_P(Regression, RefusedWithAnInputErrorNamingTheFile) {
  const fs::path file = kRegressions / GetParam();
  try {
    readWithItsReader(file);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string()) << e.what();
    EXPECT_FALSE(e.where().empty()) << "no position in: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Fuzzed, Regression, ::testing::ValuesIn(regressionFiles()),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace_if(n.begin(), n.end(), [](char c) { return !std::isalnum(uint8_t(c)); }, '_');
                           return n;
                         });

}  // namespace
}  // namespace vkvr::test
