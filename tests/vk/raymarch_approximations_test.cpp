// Parsing of the ray marcher's approximation settings: the default is exact
// (step=cells), every key is independent, preset=vtk_gpu is VTK's mapper and
// overridable, fixed-step keys with step=cells are errors, and anything
// unknown is an InputError naming the valid keys or values.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "util/error.h"
#include "vk/raymarch/approximations.h"

namespace vkvr::raymarch {
namespace {

TEST(RaymarchApproximations, DefaultIsExact) {
  const Approximations a = parseApproximations({});
  EXPECT_EQ(a.step, Step::Cells);
  EXPECT_EQ(a.tfTable, 0);
  EXPECT_EQ(a.volume, VolumeFormat::R32f);
  EXPECT_FALSE(a.volumeAsStored);
  EXPECT_EQ(a.earlyTermination, 0.0);
  const nlohmann::json j = toJson(a);
  EXPECT_EQ(j["step"], "cells");
  for (const char* fixedOnly : {"origin", "jitter", "jitter_tile", "integration", "opacity", "correction", "filter"})
    EXPECT_TRUE(j[fixedOnly].is_null()) << fixedOnly;
}

TEST(RaymarchApproximations, StepsInWorldUnitsOrVoxels) {
  const Approximations w = parseApproximations({{"step", "0.25"}});
  EXPECT_EQ(w.step, Step::Fixed);
  EXPECT_DOUBLE_EQ(w.stepLength, 0.25);
  EXPECT_FALSE(w.stepInVoxels);
  const Approximations v = parseApproximations({{"step", "0.5vox"}});
  EXPECT_DOUBLE_EQ(v.stepLength, 0.5);
  EXPECT_TRUE(v.stepInVoxels);
  EXPECT_EQ(toJson(v)["step"], "0.5vox");
  for (const char* bad : {"0", "-1", "vox", "1e400", "nan", "0.5voxel", "fast"})
    EXPECT_THROW(parseApproximations({{"step", bad}}), InputError) << bad;
}

TEST(RaymarchApproximations, EachFixedStepKeyChangesOnlyItself) {
  const std::map<std::string, std::string> base = {{"step", "0.5vox"}};
  const nlohmann::json baseJson = toJson(parseApproximations(base));
  const std::pair<std::string, std::string> single[] = {
      {"origin", "view_planes"}, {"jitter", "white"},        {"jitter", "blue"},      {"integration", "trapezoid"},
      {"integration", "preint:64"}, {"opacity", "linear"},    {"correction", "off"},   {"tf_table", "256"},
      {"filter", "hardware"},   {"filter", "nearest"},       {"volume", "r16"},       {"volume", "r8"},
      {"early_termination", "0.99"}};
  for (const auto& [key, value] : single) {
    auto kv = base;
    kv[key] = value;
    const nlohmann::json j = toJson(parseApproximations(kv));
    if (key == "early_termination") EXPECT_DOUBLE_EQ(j[key].get<double>(), 0.99);
    else EXPECT_EQ(j[key], value);
    for (const auto& [k, v] : baseJson.items())
      if (k != key && !(key == "jitter" && k == "jitter_tile")) {
        EXPECT_EQ(j[k], v) << key << "=" << value << " changed " << k;
      }
  }
  EXPECT_EQ(parseApproximations({{"step", "1"}, {"integration", "preint:64"}}).preintSize, 64);
  EXPECT_EQ(parseApproximations({{"step", "1"}, {"jitter", "blue"}, {"jitter_tile", "32"}}).jitterTile, 32);
}

TEST(RaymarchApproximations, VtkGpuPresetIsVtksMapperAndKeysOverrideIt) {
  const Approximations v = parseApproximations({{"preset", "vtk_gpu"}});
  EXPECT_EQ(v.step, Step::Fixed);
  EXPECT_DOUBLE_EQ(v.stepLength, 1.0);
  EXPECT_TRUE(v.stepInVoxels);
  EXPECT_EQ(v.origin, Origin::Entry);
  EXPECT_EQ(v.jitter, Jitter::None);
  EXPECT_EQ(v.integration, Integration::Riemann);
  EXPECT_EQ(v.opacity, OpacityModel::Linear);
  EXPECT_TRUE(v.correction);
  EXPECT_EQ(v.tfTable, 1024);
  EXPECT_EQ(v.filter, Filter::Hardware);
  EXPECT_TRUE(v.volumeAsStored);
  EXPECT_DOUBLE_EQ(v.earlyTermination, 1.0 - 1.0 / 255.0);
  EXPECT_EQ(toJson(v)["volume"], "as_stored");
  const Approximations o = parseApproximations({{"preset", "vtk_gpu"}, {"filter", "trilinear"}, {"volume", "r32f"}});
  EXPECT_EQ(o.filter, Filter::Trilinear);
  EXPECT_FALSE(o.volumeAsStored);
  EXPECT_EQ(o.tfTable, 1024);
}

TEST(RaymarchApproximations, NothingAskedForIsIgnored) {
  // Even the fixed-step defaults, given explicitly, are refused with step=cells.
  const std::map<std::string, std::string> defaults = {{"origin", "entry"}, {"jitter", "none"}, {"integration", "riemann"},
                                                       {"opacity", "exp"},  {"correction", "on"}, {"filter", "trilinear"}};
  for (const auto& [key, value] : defaults) {
    try {
      parseApproximations({{key, value}});
      FAIL() << key << " accepted with step=cells";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), key);
      EXPECT_NE(std::string(e.what()).find("applies to fixed steps"), std::string::npos) << e.what();
    }
  }
  try {
    parseApproximations({{"step", "1"}, {"jitter_tile", "16"}});
    FAIL() << "jitter_tile accepted without jitter";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "jitter_tile");
  }
  EXPECT_THROW(parseApproximations({{"step", "1"}, {"integration", "preint:64"}, {"opacity", "linear"}}), InputError);
}

TEST(RaymarchApproximations, UnknownKeysAndValuesNameTheValidOnes) {
  try {
    parseApproximations({{"stepp", "1"}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "stepp");
    EXPECT_NE(std::string(e.what()).find("early_termination"), std::string::npos) << e.what();
  }
  try {
    parseApproximations({{"step", "1"}, {"filter", "cubic"}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trilinear|hardware|nearest"), std::string::npos) << e.what();
  }
  for (const auto& [k, v] : std::map<std::string, std::string>{{"jitter_tile", "1"}, {"jitter_tile", "129"},
                                                                {"tf_table", "1"}, {"early_termination", "1"},
                                                                {"early_termination", "0"}, {"preset", "vtk"},
                                                                {"volume", "r64f"}})
    EXPECT_THROW(parseApproximations({{"step", "1"}, {"jitter", "blue"}, {k, v}}), InputError) << k << "=" << v;
  EXPECT_THROW(parseApproximations({{"step", "1"}, {"integration", "preint:1025"}}), InputError);
}

// The lighting keys (lit specs): analytic per_sample by default, each value
// parsed, in step=cells and fixed steps alike; per_voxel needs voxel
// gradients; preset=vtk_gpu takes VTK's central differences.
TEST(RaymarchApproximations, GradientAndShadingKeys) {
  const Approximations d = parseApproximations({});
  EXPECT_EQ(d.gradient, Gradient::Analytic);
  EXPECT_EQ(d.shading, ShadingRate::PerSample);
  EXPECT_EQ(toJson(d)["gradient"], "analytic");
  EXPECT_EQ(toJson(d)["shading"], "per_sample");
  for (const char* step : {"cells", "0.5vox"}) {
    EXPECT_EQ(parseApproximations({{"step", step}, {"gradient", "central"}}).gradient, Gradient::Central);
    const Approximations s = parseApproximations({{"step", step}, {"gradient", "sobel"}, {"shading", "per_voxel"}});
    EXPECT_EQ(s.gradient, Gradient::Sobel);
    EXPECT_EQ(s.shading, ShadingRate::PerVoxel);
    EXPECT_EQ(toJson(s)["gradient"], "sobel");
    EXPECT_EQ(toJson(s)["shading"], "per_voxel");
  }
  EXPECT_EQ(parseApproximations({{"preset", "vtk_gpu"}}).gradient, Gradient::Central);
  EXPECT_EQ(parseApproximations({{"preset", "vtk_gpu"}, {"gradient", "analytic"}}).gradient, Gradient::Analytic);
  try {
    parseApproximations({{"shading", "per_voxel"}});
    FAIL() << "per_voxel accepted with the analytic gradient";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "shading");
    EXPECT_NE(std::string(e.what()).find("gradient=central"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseApproximations({{"gradient", "sobel5"}}), InputError);
  EXPECT_THROW(parseApproximations({{"shading", "per_fragment"}}), InputError);
}

TEST(RaymarchApproximations, SplitsTheCommandLineList) {
  const auto m = splitApproximationList("step=0.5vox,jitter=blue");
  EXPECT_EQ(m.at("step"), "0.5vox");
  EXPECT_EQ(m.at("jitter"), "blue");
  EXPECT_THROW(splitApproximationList("step"), InputError);
  EXPECT_THROW(splitApproximationList("step=1,step=2"), InputError);
  EXPECT_NE(approximationHelp().find("jitter_tile=N"), std::string::npos);
}

}  // namespace
}  // namespace vkvr::raymarch
