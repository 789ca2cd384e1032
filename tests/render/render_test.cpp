// render/render.h: the request applied to the spec before any mesh is read,
// the method picked by name, and the header every rendered image carries.
#include "render/render.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "exact/exact_integrator.h"
#include "spec/render_method.h"
#include "util/error.h"

namespace vkvr {
namespace {

const std::filesystem::path kCube = std::filesystem::path(VKVR_TEST_DATA) / "regression" / "cube_ortho.json";

TEST(Render, RequestOverridesSizeMethodAndSettingsKeyByKey) {
  Spec base = loadSpec(kCube);
  base.renderer.approximations = {{"sort", "centroid"}, {"tf", "pre"}};
  RenderRequest request;
  request.method = "pt";
  request.width = 24;
  request.height = 16;
  request.approximations = {{"sort", "none"}};
  const Spec spec = resolveRenderSpec(base, request);
  EXPECT_EQ(24, spec.image.width);
  EXPECT_EQ(16, spec.image.height);
  EXPECT_EQ("pt", spec.renderer.method);
  EXPECT_EQ((std::map<std::string, std::string>{{"sort", "none"}, {"tf", "pre"}}), spec.renderer.approximations);
  EXPECT_EQ(base.view, spec.view);  // the view window is kept
  // No method in the request keeps the spec's.
  EXPECT_EQ("exact", resolveRenderSpec(loadSpec(kCube), {}).renderer.method);
}

TEST(Render, BadRequestsNameWhatIsWrong) {
  const Spec spec = loadSpec(kCube);
  RenderRequest unknown;
  unknown.method = "raytrace";
  try {
    resolveRenderSpec(spec, unknown);
    FAIL() << "an unknown method was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ("--method", e.where());
    EXPECT_NE(std::string(e.what()).find("expected one of exact, pt"), std::string::npos) << e.what();
  }
  RenderRequest badSetting;
  badSetting.method = "pt";
  badSetting.approximations = {{"integration", "psi:1"}};
  badSetting.names.approximations = "approx";
  try {
    resolveRenderSpec(spec, badSetting);
    FAIL() << "psi:1 was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ("approx", e.file());
    EXPECT_EQ("integration", e.where());
  }
  RenderRequest huge;
  huge.width = 1 << 14;
  huge.height = 1 << 14;
  EXPECT_THROW(resolveRenderSpec(spec, huge), InputError);
  RenderRequest empty;
  empty.width = 0;
  EXPECT_THROW(resolveRenderSpec(spec, empty), InputError);
}

TEST(Render, OptionsTheMethodWouldIgnoreAreRefusedInTheCallersSpelling) {
  const Spec spec = loadSpec(kCube);  // method exact
  RenderRequest approx;
  approx.approximations = {{"sort", "none"}};
  approx.names = {"method", "approx", "device", "threads"};
  try {
    resolveRenderSpec(spec, approx);
    FAIL() << "approximations were accepted for method exact";
  } catch (const InputError& e) {
    EXPECT_EQ("approx", e.where());
    EXPECT_NE(std::string(e.what()).find("add method pt"), std::string::npos) << e.what();
  }
  RenderRequest threads;
  threads.method = "pt";
  threads.threads = 2;
  try {
    resolveRenderSpec(spec, threads);
    FAIL() << "--threads was accepted for method pt";
  } catch (const InputError& e) {
    EXPECT_EQ("--threads", e.where());
    EXPECT_NE(std::string(e.what()).find("drop --threads, or use --method exact"), std::string::npos) << e.what();
  }
}

TEST(Render, EveryMethodOfTheTableHasARenderer) {
  for (const RenderMethod& m : renderMethods()) {
    RenderRequest request;
    request.method = std::string(m.name);
    request.width = 4;
    request.height = 4;
    const Spec spec = resolveRenderSpec(loadSpec(kCube), request);
    const RenderResult r = renderSpec(spec, loadVolumes(spec), request);
    EXPECT_EQ(std::string(m.name), r.renderer["method"]);
    EXPECT_EQ(4, r.image.width);
  }
}

TEST(Render, ExactMethodIsTheExactIntegratorAndTheHeaderRecordsTheSpec) {
  RenderRequest request;
  request.width = 20;
  request.height = 12;
  const Spec spec = resolveRenderSpec(loadSpec(kCube), request);
  const std::vector<Volume> volumes = loadVolumes(spec);
  const RenderResult r = renderSpec(spec, volumes, request);
  const ImageRGBA direct = renderExact(spec, volumes, {});
  EXPECT_EQ(direct.rgba, r.image.rgba);
  EXPECT_EQ("exact", r.renderer["method"]);
  const auto attributes = renderAttributes(spec, r);
  EXPECT_EQ(toJsonString(spec), attributes.at(kSpecAttribute));
  EXPECT_EQ(r.renderer, nlohmann::json::parse(attributes.at(kRendererAttribute)));
}

}  // namespace
}  // namespace vkvr
