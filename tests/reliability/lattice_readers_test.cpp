// Every lattice reader (vti, vtr, nrrd, nifti, slc) on damaged copies of the
// small files of tests/data/lattice (written by pynrrd, nibabel and VTK):
// every file cut short at many places must be refused with an InputError
// naming the file and a place in it; thousands of random byte mutations
// must end in a grid or an InputError, never a crash, a hang or another
// exception; and `vkvr info` on a cut file exits 2 with a located message.
#include <algorithm>
#include <random>

#include "mesh/readers.h"
#include "reliability/reliability_util.h"
#include "util/error.h"

namespace vkvr::test {
namespace {

const fs::path kLattice = fs::path(VKVR_TEST_DATA) / "lattice";

RegularGrid readLattice(const fs::path& file, const std::string& ext) {
  if (ext == ".vti") return readVti(file);
  if (ext == ".vtr") return readVtr(file);
  if (ext == ".nrrd") return readNrrd(file);
  if (ext == ".slc") return readSlc(file);
  return readNifti(file);  // .nii, .nii.gz
}

std::string extensionOf(const std::string& name) {
  return name.ends_with(".nii.gz") ? ".nii.gz" : fs::path(name).extension().string();
}

std::vector<std::string> samples() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kLattice))
    if (e.path().extension() != ".md" && e.path().extension() != ".py") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class LatticeReaderDamage : public Scratch, public ::testing::WithParamInterface<std::string> {};

const std::regex kPlace(R"((line|byte) [0-9]+)");

TEST_P(LatticeReaderDamage, EveryCutIsRefusedAndLocated) {
  const std::string name = GetParam(), ext = extensionOf(name);
  const std::string full = readBytes(kLattice / name);
  ASSERT_NO_THROW(readLattice(kLattice / name, ext));
  // Cuts all through the file, but not into its last 32 bytes: a text file cut
  // inside its last number (or after its last closing tag) may still be whole.
  ASSERT_GT(full.size(), 64u);
  const size_t step = std::max<size_t>(1, (full.size() - 32) / 97);
  int cuts = 0;
  for (size_t len = 0; len + 32 < full.size(); len += step, ++cuts) {
    const fs::path file = path("cut" + ext);
    writeBytes(file, full.substr(0, len));
    try {
      readLattice(file, ext);
      ADD_FAILURE() << name << " cut to " << len << " bytes was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file.string()) << e.what();
      EXPECT_TRUE(std::regex_search(e.where(), kPlace)) << name << " cut to " << len << ": " << e.what();
    }
  }
  EXPECT_GE(cuts, 5);
}

TEST_P(LatticeReaderDamage, MutationsEndInAGridOrAnInputError) {
  const std::string name = GetParam(), ext = extensionOf(name);
  const std::string full = readBytes(kLattice / name);
  std::mt19937 rng(std::hash<std::string>{}(name));
  int refused = 0;
  for (int m = 0; m < 400; ++m) {
    std::string bytes = full;
    const int flips = 1 + int(rng() % 4);
    for (int k = 0; k < flips; ++k) bytes[rng() % bytes.size()] = char(rng() % 256);
    const fs::path file = path("mutated" + ext);
    writeBytes(file, bytes);
    try {
      readLattice(file, ext);
    } catch (const InputError& e) {
      ++refused;
      EXPECT_EQ(e.file().empty(), false) << e.what();
      EXPECT_FALSE(e.where().empty()) << name << " mutation " << m << ": " << e.what();
    }
  }
  EXPECT_GT(refused, 0) << name;
}

TEST_P(LatticeReaderDamage, InfoOnACutFileExits2Located) {
  const std::string name = GetParam(), ext = extensionOf(name);
  const std::string full = readBytes(kLattice / name);
  const fs::path file = path("half" + ext);
  writeBytes(file, full.substr(0, full.size() / 2));
  expectLocatedError(runVkvr("info " + file.string()), file);
}

INSTANTIATE_TEST_SUITE_P(Samples, LatticeReaderDamage, ::testing::ValuesIn(samples()), [](const auto& info) {
  std::string n = info.param;
  std::replace_if(n.begin(), n.end(), [](char c) { return !std::isalnum(uint8_t(c)); }, '_');
  return n;
});

}  // namespace
}  // namespace vkvr::test
