// readNifti on files written by nibabel (tests/mesh/writers/nifti_files.py:
// every scalar datatype, .nii and .nii.gz, both byte orders, sform / qform /
// both / neither, scaling, 4-D with one volume) against the values nibabel
// was given and the positions of nibabel's own affine; the files it must
// refuse; hand-damaged headers; and the real statistical map of
// ../shared/data/nifti_stat_map (PROVENANCE.md) against nibabel's reading.
#include <gtest/gtest.h>

#include <cstring>
#include <set>

#include "mesh/lattice_test_util.h"
#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"
#include "util/error.h"

namespace vkvr {
namespace {

namespace fs = std::filesystem;

const fs::path kStatMap = test::sharedData("nifti_stat_map/image_10426.nii.gz");

const test::WriterRun& nibabel() {
  return test::runWriter("nifti_files.py", fs::exists(kStatMap) ? kStatMap.string() : "");
}

TEST(NiftiWrittenByNibabel, EveryFileReadsAsWritten) {
  const test::WriterRun& run = nibabel();
  ASSERT_TRUE(run.error.empty()) << run.error;
  ASSERT_GE(run.manifest["files"].size(), 45u);
  for (const auto& f : run.manifest["files"]) {
    const std::string name = f["path"];
    SCOPED_TRACE(name + " (" + f["note"].get<std::string>() + ")");
    test::expectAsWritten(readNifti(run.dir / name), f);
  }
}

TEST(NiftiWrittenByNibabel, CoversEveryDatatypeCompressionAndByteOrder) {
  const test::WriterRun& run = nibabel();
  ASSERT_TRUE(run.error.empty()) << run.error;
  std::set<std::string> names;
  for (const auto& f : run.manifest["files"]) names.insert(f["path"].get<std::string>());
  for (const char* t : {"int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "float32", "float64"})
    for (const char* v : {"_little.nii", "_big.nii", "_little.nii.gz", "_big.nii.gz"})
      EXPECT_TRUE(names.count(t + std::string(v))) << t << v;
  for (const char* n : {"qform.nii", "both.nii.gz", "pixdim.nii", "scaled.nii", "one_volume_4d.nii"})
    EXPECT_TRUE(names.count(n)) << n;
}

TEST(NiftiWrittenByNibabel, RefusalsNameTheFieldAndItsByte) {
  const test::WriterRun& run = nibabel();
  ASSERT_TRUE(run.error.empty()) << run.error;
  ASSERT_EQ(run.manifest["refused"].size(), 6u);
  for (const auto& r : run.manifest["refused"]) {
    const fs::path file = run.dir / r["path"].get<std::string>();
    try {
      readNifti(file);
      ADD_FAILURE() << file << " was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file.string());
      EXPECT_EQ(e.where().rfind(r["where"].get<std::string>(), 0), 0u) << e.what();
      for (const auto& w : r["words"])
        EXPECT_NE(std::string(e.what()).find(w.get<std::string>()), std::string::npos) << e.what();
    }
  }
}

TEST(NiftiReader, ScalingAndPlacementAreNoted) {
  const test::WriterRun& run = nibabel();
  ASSERT_TRUE(run.error.empty()) << run.error;
  const RegularGrid scaled = readNifti(run.dir / "scaled.nii");
  EXPECT_NE(std::find(scaled.diagnostics.notes.begin(), scaled.diagnostics.notes.end(),
                      "NIfTI: values scaled by scl_slope 0.5, scl_inter -3"),
            scaled.diagnostics.notes.end());
  const RegularGrid q = readNifti(run.dir / "qform.nii");
  EXPECT_EQ(q.diagnostics.notes.front().rfind("NIfTI: placed by the qform (scanner)", 0), 0u)
      << q.diagnostics.notes.front();
  EXPECT_LT(glm::determinant(q.axes), 0.0);  // qfac -1 with a proper rotation: a reflection
}

// ---- hand-damaged headers -------------------------------------------------------

std::string bytesOf(const fs::path& p) { return test::readText(p); }

template <typename T>
void put(std::string& s, size_t offset, T v) {
  std::memcpy(s.data() + offset, &v, sizeof v);
}

std::string damaged(const std::string& name, std::string bytes, std::initializer_list<std::string> parts) {
  const fs::path file = test::writeTemp(name, bytes);
  return test::expectInputError([&] { readNifti(file); }, file.string(), parts);
}

TEST(NiftiReader, DamagedHeadersNameTheField) {
  const test::WriterRun& run = nibabel();
  ASSERT_TRUE(run.error.empty()) << run.error;
  const std::string good = bytesOf(run.dir / "int16_little.nii");  // 4 x 3 x 2 int16 at vox_offset 352
  std::string b = good;
  put<int32_t>(b, 0, 349);
  damaged("sizeof.nii", b, {"byte 0 (sizeof_hdr)", "349"});
  b = good;
  std::memcpy(b.data() + 344, "abc", 4);
  damaged("magic.nii", b, {"byte 344 (magic)", "n+1"});
  b = good;
  put<int16_t>(b, 72, 8);
  damaged("bitpix.nii", b, {"byte 72 (bitpix)", "INT16"});
  b = good;
  put<int16_t>(b, 70, 99);
  damaged("datatype.nii", b, {"byte 70 (datatype)", "99"});
  b = good;
  put<float>(b, 108, 100.0f);
  damaged("voxoffset.nii", b, {"byte 108 (vox_offset)", ">= 352"});
  b = good;
  put<int16_t>(b, 44, 1);
  damaged("flat.nii", b, {"byte 42 (dim[1..3])", "no volume cells"});
  b = good;
  put<int16_t>(b, 46, 30000);  // 4 x 3 x 30000 int16 samples in a file of 400 bytes
  damaged("huge.nii", b, {"byte 352 (data)", "more than the file can hold (400 bytes)"});
  b = good;
  put<int16_t>(b, 254, 0);
  put<int16_t>(b, 252, 0);
  put<float>(b, 80, -1.0f);  // pixdim scaling with a negative voxel size
  damaged("pixdim.nii", b, {"byte 80 (pixdim[1])"});
  b = good;
  put<float>(b, 280, std::nanf(""));
  damaged("sform.nii", b, {"byte 280", "not finite"});
  damaged("cut.nii", good.substr(0, good.size() - 5), {"byte 352 (data)", "need 400 bytes", "(395 bytes)"});
  damaged("short.nii", good.substr(0, 200), {"byte 0 (header)", "348-byte"});
  const std::string gz = bytesOf(run.dir / "int16_little.nii.gz");
  damaged("cut.nii.gz", gz.substr(0, gz.size() - 4), {"truncated"});
  std::string flipped = gz;
  flipped[gz.size() / 2] = char(flipped[gz.size() / 2] ^ 0x55);
  damaged("flipped.nii.gz", flipped, {"byte"});
}

// ---- real data ---------------------------------------------------------------------

TEST(NiftiRealData, StatMapPlacedBySformAsNibabelReadsIt) {
  if (!fs::exists(kStatMap)) GTEST_SKIP() << "no shared data " << kStatMap;
  const test::WriterRun& run = nibabel();
  ASSERT_TRUE(run.error.empty()) << run.error;
  const auto& real = run.manifest["real"];
  const RegularGrid g = readNifti(kStatMap);
  // PROVENANCE.md: 53 x 63 x 46 float32, sform_code 2, rows (-3,0,0,78) (0,3,0,-112) (0,0,3,-50).
  EXPECT_EQ(g.dims, (std::array<int, 3>{53, 63, 46}));
  EXPECT_EQ(g.sampleType, "float32");
  EXPECT_EQ(real["sform_code"], 2);
  EXPECT_EQ(g.point(0, 0, 0), glm::dvec3(78, -112, -50));
  EXPECT_EQ(g.point(52, 62, 45), glm::dvec3(78 - 3 * 52, -112 + 3 * 62, -50 + 3 * 45));
  EXPECT_EQ(g.axes[0], glm::dvec3(-1, 0, 0));  // x decreases with i: not mirrored
  test::expectPositions(g, real["positions"], "image_10426");
  EXPECT_EQ(g.fields[0].values, test::readDoubles(run.dir / "real.f64"));  // nibabel's get_fdata, bit for bit
}

}  // namespace
}  // namespace vkvr
