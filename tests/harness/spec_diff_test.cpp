#include "spec_diff.h"

#include <gtest/gtest.h>

#include "image/image.h"

using namespace vkvr::harness;

TEST(SpecDiff, ListsDifferingLeavesByJsonPointer) {
  const std::map<std::string, std::string> a = {
      {vkvr::kSpecAttribute, R"({"view": {"eye": [0, 0, 5], "near": 0.01}, "image": {"width": 64}})"},
      {vkvr::kRendererAttribute, R"({"method": "pt", "approximations": {"sort": "centroid"}})"}};
  const std::map<std::string, std::string> b = {
      {vkvr::kSpecAttribute, R"({"view": {"eye": [0, 0, 6], "near": 0.01}, "image": {"width": 64}, "extra": true})"},
      {vkvr::kRendererAttribute, R"({"method": "exact", "approximations": {}})"}};
  const SpecDiff d = specDiff(a, b);
  EXPECT_TRUE(d.a_has_spec);
  EXPECT_TRUE(d.b_has_spec);
  std::map<std::string, std::pair<nlohmann::json, nlohmann::json>> got;
  for (const auto& p : d.differences) got[p.key] = {p.a, p.b};
  ASSERT_EQ(4u, got.size());
  EXPECT_EQ(5, got["vkvr.spec/view/eye/2"].first);
  EXPECT_EQ(6, got["vkvr.spec/view/eye/2"].second);
  EXPECT_TRUE(got["vkvr.spec/extra"].first.is_null());
  EXPECT_EQ("pt", got["vkvr.renderer/method"].first);
  EXPECT_EQ("centroid", got["vkvr.renderer/approximations/sort"].first);
}

TEST(SpecDiff, SameSpecsAndMissingSpecs) {
  const std::map<std::string, std::string> a = {{vkvr::kSpecAttribute, R"({"x": 1})"}};
  EXPECT_TRUE(specDiff(a, a).differences.empty());
  const SpecDiff d = specDiff(a, {});
  EXPECT_FALSE(d.b_has_spec);
  ASSERT_EQ(1u, d.differences.size());
  EXPECT_EQ("vkvr.spec/x", d.differences[0].key);
  // A non-JSON attribute is compared as a whole string.
  const SpecDiff s = specDiff({{vkvr::kRendererAttribute, "exact 1.0"}}, {{vkvr::kRendererAttribute, "pt"}});
  ASSERT_EQ(1u, s.differences.size());
  EXPECT_EQ("vkvr.renderer", s.differences[0].key);
  EXPECT_EQ("exact 1.0", s.differences[0].a);
}
