#include "verdict.h"

#include <gtest/gtest.h>

using namespace vkvr::harness;

TEST(Verdict, SharesAndDominantClass) {
  const Verdict v = classifyDifference(30, -60, 10);  // the bias magnitude counts
  EXPECT_EQ("bias", v.dominant);
  EXPECT_DOUBLE_EQ(0.3, v.noise);
  EXPECT_DOUBLE_EQ(0.6, v.bias);
  EXPECT_DOUBLE_EQ(0.1, v.structured);
  EXPECT_EQ("noise", classifyDifference(5, 1, 2).dominant);
  EXPECT_EQ("structured", classifyDifference(1, 1, 2).dominant);
  EXPECT_EQ("structured", classifyDifference(2, 0, 2).dominant);  // ties favour structure
  const Verdict none = classifyDifference(0, 0, 0);
  EXPECT_EQ("none", none.dominant);
  EXPECT_EQ(0.0, none.noise + none.bias + none.structured);
}
