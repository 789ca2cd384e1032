// readNrrd on files written by pynrrd (tests/mesh/writers/nrrd_files.py:
// every type, raw/gzip/ascii, both byte orders, attached and detached, every
// placement, line and byte skips) against the writer's values and positions;
// and on hand-written headers that must be refused, naming the line or byte.
#include <gtest/gtest.h>

#include <set>

#include <zlib.h>

#include "mesh/lattice_test_util.h"
#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"
#include "util/error.h"

namespace vkvr {
namespace {

namespace fs = std::filesystem;

const test::WriterRun& pynrrd() { return test::runWriter("nrrd_files.py"); }

TEST(NrrdWrittenByPynrrd, EveryFileReadsAsWritten) {
  const test::WriterRun& run = pynrrd();
  ASSERT_TRUE(run.error.empty()) << run.error;
  ASSERT_GE(run.manifest["files"].size(), 60u);
  for (const auto& f : run.manifest["files"]) {
    const std::string name = f["path"];
    SCOPED_TRACE(name + " (" + f["note"].get<std::string>() + ")");
    const RegularGrid g = readNrrd(run.dir / name);
    EXPECT_FALSE(g.rectilinear);
    test::expectAsWritten(g, f);
  }
}

TEST(NrrdWrittenByPynrrd, CoversEveryTypeEncodingAndByteOrder) {
  // The matrix the test above walks, so that a writer change cannot shrink it unseen.
  const test::WriterRun& run = pynrrd();
  ASSERT_TRUE(run.error.empty()) << run.error;
  std::set<std::string> names;
  for (const auto& f : run.manifest["files"]) names.insert(f["path"].get<std::string>());
  for (const char* t : {"int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "float32", "float64"})
    for (const char* variant : {"raw_little", "raw_big", "gzip_little", "gzip_big", "ascii_little"})
      EXPECT_TRUE(names.count(std::string(t) + "_" + variant + ".nrrd")) << t << " " << variant;
  for (const char* n : {"directions.nrrd", "spacings.nrrd", "axis_mins.nrrd", "detached_raw.nhdr", "detached_gzip.nhdr",
                        "detached_ascii.nhdr", "skip_raw.nhdr", "skip_raw_end.nhdr", "skip_gzip.nhdr", "skip_ascii.nhdr"})
    EXPECT_TRUE(names.count(n)) << n;
}

// ---- refusals -----------------------------------------------------------------

const std::string kHeader = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n";

fs::path nrrdFile(const std::string& name, const std::string& contents) { return test::writeTemp(name, contents); }

std::string refused(const std::string& name, const std::string& contents, std::initializer_list<std::string> parts) {
  const fs::path file = nrrdFile(name, contents);
  return test::expectInputError([&] { readNrrd(file); }, file.string(), parts);
}

TEST(NrrdRefusals, HeaderProblemsNameTheirLine) {
  refused("magic.nrrd", "NRRD0009\n", {"line 1", "magic"});
  refused("dim2.nrrd", "NRRD0004\ntype: uint8\ndimension: 2\nsizes: 2 2\nencoding: raw\n\n1234",
          {"line 3", "dimension", "3-D"});
  refused("dim4.nrrd", "NRRD0004\ntype: float\ndimension: 4\nsizes: 3 2 2 2\nencoding: raw\n\n",
          {"line 3", "3-D NRRD volumes only"});
  refused("unknown.nrrd", kHeader + "spacing: 1 1 1\n\n12345678", {"line 6", "unknown NRRD field 'spacing'"});
  refused("twice.nrrd", kHeader + "type: uint8\n\n12345678", {"line 6", "given twice", "line 2"});
  refused("endian.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n0123456789abcdef",
          {"line 5", "endian"});
  refused("bzip.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n\nx",
          {"line 5", "bzip2", "not read"});
  refused("type.nrrd", "NRRD0004\ntype: block\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n12345678",
          {"line 2", "scalar type"});
  refused("sizes.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2\nencoding: raw\n\n1234",
          {"line 4", "3 sizes"});
  refused("flat.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 1\nencoding: raw\n\n1234",
          {"line 4", "no volume cells"});
  refused("none.nrrd", kHeader + "space: RAS\nspace directions: none (0,1,0) (0,0,1)\n\n12345678",
          {"line 7", "'none'"});
  refused("kinds.nrrd", kHeader + "kinds: RGB-color domain domain\n\n12345678", {"line 6", "RGB-color"});
  refused("time.nrrd", kHeader + "space: right-anterior-superior-time\n\n12345678", {"line 6", "3-D space"});
  refused("both.nrrd", kHeader + "space dimension: 3\nspace directions: (1,0,0) (0,1,0) (0,0,1)\nspacings: 1 1 1\n\n1234",
          {"line 8", "space directions"});
  refused("zero.nrrd", kHeader + "space dimension: 3\nspace directions: (1,0,0) (0,0,0) (0,0,1)\n\n12345678",
          {"line 7", "zero"});
  refused("noblank.nrrd", kHeader, {"blank line"});
  refused("list.nrrd", kHeader + "data file: LIST\na.raw\n", {"line 6", "LIST"});
}

TEST(NrrdRefusals, DataProblemsNameTheirByte) {
  // 8 samples promised, 5 there, after the blank line.
  refused("short.nrrd", kHeader + "\n12345", {"byte " + std::to_string(kHeader.size() + 1), "ends after 5 bytes"});
  refused("skip.nrrd", kHeader + "byte skip: 9\n\n12345678", {"byte skip 9"});
  refused("lines.nrrd", kHeader + "line skip: 4\n\none\ntwo\n", {"line skip 4"});
  const std::string ascii = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n";
  refused("ascii.nrrd", ascii + "1 2 3 300 5 6 7 8\n", {"byte " + std::to_string(ascii.size() + 6), "300", "uint8"});
  refused("asciiword.nrrd", ascii + "1 2 x 4 5 6 7 8\n", {"byte " + std::to_string(ascii.size() + 4), "'x'"});
  refused("asciiend.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: txt\nbyte skip: -1\n\n1",
          {"line 6", "-1"});
  // gzip: a stream that is not one, and one cut short.
  refused("gz.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\nnot gzip at all",
          {"byte", "corrupt compressed data"});
  std::string packed(64, '\0');
  uLongf len = uLongf(packed.size());
  ASSERT_EQ(compress(reinterpret_cast<Bytef*>(packed.data()), &len, reinterpret_cast<const Bytef*>("12345678"), 8),
            Z_OK);
  refused("gzcut.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: gz\n\n" + packed.substr(0, len - 6),
          {"truncated"});
}

TEST(NrrdRefusals, DetachedDataProblemsNameTheDataFile) {
  const fs::path header = nrrdFile("detached.nhdr", kHeader + "data file: absent.raw\n");
  test::expectInputError([&] { readNrrd(header); }, (header.parent_path() / "absent.raw").string(),
                         {"cannot open", "line 6", header.string()});
  const fs::path zero = nrrdFile("zero.nhdr", kHeader + "data file: /dev/zero\n");
  test::expectInputError([&] { readNrrd(zero); }, "/dev/zero", {"not a regular file"});
  nrrdFile("short.raw", "123");
  const fs::path shortData = nrrdFile("short.nhdr", kHeader + "data file: short.raw\n");
  test::expectInputError([&] { readNrrd(shortData); }, (shortData.parent_path() / "short.raw").string(),
                         {"byte 0", "ends after 3 bytes", "data file of " + shortData.string()});
}

TEST(NrrdRefusals, AbsurdSizesAreRefusedBeforeAllocation) {
  // 10^9 samples claimed by a file of a few bytes (raw, gzip and text).
  for (const char* encoding : {"raw", "gzip", "ascii"})
    refused(std::string("huge_") + encoding + ".nrrd",
            "NRRD0004\ntype: double\ndimension: 3\nsizes: 1000 1000 1000\nendian: little\nencoding: " +
                std::string(encoding) + "\n\n12345678",
            {"byte"});
}

TEST(NrrdReader, HeaderFormsAndNotes) {
  // Comments, key:=value pairs, CRLF lines, the old field spellings, C type names, a trailing byte noted.
  const fs::path file =
      nrrdFile("forms.nrrd", "NRRD0001\r\n# a comment\r\ntype: unsigned char\r\ndimension: 3\r\nsizes: 2 2 2\r\n"
                             "encoding: raw\r\nmy key:=my value\r\nbyteskip: 2\r\nspacings: 2 3 4\r\n\r\n"
                             "..\x01\x02\x03\x04\x05\x06\x07\x08\n");
  const RegularGrid g = readNrrd(file);
  EXPECT_EQ(g.fields[0].values, (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(g.point(1, 1, 1), glm::dvec3(2, 3, 4));
  ASSERT_EQ(g.diagnostics.notes.size(), 1u);
  EXPECT_EQ(g.diagnostics.notes[0], "NRRD: 1 bytes after the data ignored");
}

}  // namespace
}  // namespace vkvr
