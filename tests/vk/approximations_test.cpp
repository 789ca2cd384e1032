// Parsing of the PT approximation settings: defaults are exact, every key is
// independent, preset=vtk is overridable, and anything unknown is an
// InputError that names the valid keys or values.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "util/error.h"
#include "vk/pt/approximations.h"

namespace vkvr::pt {
namespace {

TEST(Approximations, DefaultIsAllExact) {
  const Approximations a = parseApproximations({});
  EXPECT_EQ(a.integration, Integration::Exact);
  EXPECT_EQ(a.tf, TransferOrder::Post);
  EXPECT_EQ(a.interp, Interpolation::Perspective);
  EXPECT_EQ(a.framebuffer, FramebufferFormat::Rgba32f);
  EXPECT_EQ(a.opacity, OpacityModel::Exp);
  EXPECT_EQ(a.sort, VisibilitySort::Mpvonc);
  EXPECT_FALSE(a.quantizeVertexColors);
}

TEST(Approximations, EachKeyChangesOnlyItself) {
  const Approximations base = parseApproximations({});
  const nlohmann::json baseJson = toJson(base);
  const std::map<std::string, std::string> single[] = {
      {{"integration", "psi:64"}}, {{"integration", "preint:32"}}, {{"integration", "average"}},
      {{"integration", "gouraud"}}, {{"tf", "pre"}}, {{"interp", "screen"}}, {{"framebuffer", "rgba16f"}},
      {{"framebuffer", "rgba8"}}, {{"opacity", "linear"}}, {{"sort", "centroid"}}, {{"sort", "none"}}, {{"point_light", "centroid"}},
      {{"objects", "depth_test"}}, {{"isosurface", "split"}}};
  for (const auto& kv : single) {
    const nlohmann::json j = toJson(parseApproximations(kv));
    const auto& [key, value] = *kv.begin();
    EXPECT_EQ(j[key], value);
    for (const auto& [k, v] : baseJson.items()) {
      if (k != key) {
        EXPECT_EQ(j[k], v) << key << "=" << value << " changed " << k;
      }
    }
  }
  EXPECT_EQ(parseApproximations({{"integration", "psi:64"}}).tableSize, 64);
}

TEST(Approximations, VtkPresetIsVtksMapperAndKeysOverrideIt) {
  const Approximations v = parseApproximations({{"preset", "vtk"}});
  EXPECT_EQ(v.integration, Integration::Average);
  EXPECT_EQ(v.tf, TransferOrder::Pre);
  EXPECT_EQ(v.interp, Interpolation::Screen);
  EXPECT_EQ(v.sort, VisibilitySort::Centroid);
  EXPECT_EQ(v.framebuffer, FramebufferFormat::Rgba32f);
  EXPECT_EQ(v.opacity, OpacityModel::Exp);
  EXPECT_TRUE(v.quantizeVertexColors);
  EXPECT_EQ(parseApproximations({{"preset", "vtk"}, {"sort", "mpvonc"}}).sort, VisibilitySort::Mpvonc);
}

TEST(Approximations, UnknownKeysAndValuesNameTheValidOnes) {
  try {
    parseApproximations({{"integraton", "exact"}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("integraton"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("integration, tf, interp, framebuffer, opacity, sort, point_light, objects, isosurface, preset"), std::string::npos);
  }
  try {
    parseApproximations({{"framebuffer", "rgb10"}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rgba32f|rgba16f|rgba8"), std::string::npos) << e.what();
  }
  for (const char* bad : {"psi:", "psi:1", "psi:x", "psi:64x", "preint:99999", "preint:129", "exactly"})
    EXPECT_THROW(parseApproximations({{"integration", bad}}), InputError) << bad;
  EXPECT_EQ(parseApproximations({{"integration", "preint:128"}}).tableSize, 128);
  EXPECT_EQ(parseApproximations({{"integration", "psi:4096"}}).tableSize, 4096);
  EXPECT_THROW(parseApproximations({{"preset", "paraview"}}), InputError);
}

TEST(Approximations, SplitsTheCommandLineList) {
  const auto m = splitApproximationList("integration=psi:128,sort=none");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m.at("integration"), "psi:128");
  EXPECT_EQ(m.at("sort"), "none");
  EXPECT_TRUE(splitApproximationList("").empty());
  EXPECT_THROW(splitApproximationList("sort"), InputError);
  EXPECT_THROW(splitApproximationList("sort=none,sort=centroid"), InputError);
  EXPECT_THROW(splitApproximationList("=none"), InputError);
}

TEST(Approximations, HelpListsEveryKeyAndValue) {
  const std::string help = approximationHelp();
  for (const auto& k : approximationKeys()) {
    EXPECT_NE(help.find(k.key + "=" + k.values), std::string::npos) << k.key;
  }
}

}  // namespace
}  // namespace vkvr::pt
