#include <gtest/gtest.h>

#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"

namespace vkvr {
namespace {

TEST(Off, TwoTetsWithScalars) {
  const TetMesh m = readOff(test::testData("mesh/two_tets.off"));
  ASSERT_EQ(m.points.size(), 5u);
  EXPECT_EQ(m.points[4], glm::dvec3(1, 1, 1));
  ASSERT_EQ(m.tets.size(), 2u);
  EXPECT_EQ(m.diagnostics.inverted_cells, 1);  // the second tet is listed inside out
  EXPECT_GT(test::minTetVolume(m), 0.0);
  EXPECT_NEAR(test::meshVolume(m), 1.0 / 6.0 + 1.0 / 3.0, 1e-12);  // corner tet + (1,2,4,3)
  EXPECT_EQ(test::facesSeen(m, 2), 1);
  const MeshField* s = m.findField("scalar");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->values, (std::vector<double>{0.5, 1.5, 2.5, 3.5, -1}));
}

TEST(Off, CoordinatesOnlyAndCountPrefixedTets) {
  const auto file = test::writeTemp("plain.off", "OFF\n4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n4 0 1 2 3\n");
  const TetMesh m = readOff(file);
  EXPECT_EQ(m.tets.size(), 1u);
  EXPECT_TRUE(m.fields.empty());
}

struct OffCorruption {
  const char* name;
  std::string from, to;
  std::vector<std::string> expect;
};

void PrintTo(const OffCorruption& c, std::ostream* os) { *os << c.name; }

class OffCorrupt : public testing::TestWithParam<OffCorruption> {};

TEST_P(OffCorrupt, FailsWithFileAndLine) {
  const auto& c = GetParam();
  std::string t = test::readText(test::testData("mesh/two_tets.off"));
  const size_t at = t.find(c.from);
  ASSERT_NE(at, std::string::npos);
  t.replace(at, c.from.size(), c.to);
  const auto file = test::writeTemp(std::string(c.name) + ".off", t);
  std::vector<std::string> parts = c.expect;
  test::expectInputError([&] { readOff(file); }, file.string(), {parts.at(0), parts.at(1)});
}

INSTANTIATE_TEST_SUITE_P(
    Variants, OffCorrupt,
    testing::Values(OffCorruption{"bad_counts", "5 2", "5 x", {"line 2", "tet count"}},
                    OffCorruption{"zero_vertices", "5 2", "0 2", {"line 2", "vertex count"}},
                    OffCorruption{"missing_scalar", "1 0 0 1.5", "1 0 0", {"line 4", "vertex 1"}},
                    OffCorruption{"nan_coordinate", "0 1 0 2.5", "0 nan 0 2.5", {"line 5", "non-finite"}},
                    OffCorruption{"index_out_of_range", "1 2 4 3", "1 2 5 3", {"line 9", "index 5 out of range"}},
                    OffCorruption{"three_indices", "1 2 4 3", "1 2 4", {"line 9", "expected 4 vertex indices"}},
                    OffCorruption{"too_few_tets", "5 2", "5 3", {"line 10", "after 2 of 3 tets"}},
                    OffCorruption{"too_many_vertices", "5 2", "6 2", {"line 10", "after 1 of 2 tets"}},
                    OffCorruption{"extra_data", "5 2", "5 1", {"line 9", "unexpected data"}},
                    OffCorruption{"truncated", "0 1 2 3\n1 2 4 3\n", "0 1 2 3\n", {"line 9", "after 1 of 2"}}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace vkvr
