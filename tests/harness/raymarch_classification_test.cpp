// The paper's classification on real ray-marcher renders (issue 18): the
// constructed blobs scene (tests/data/regression/blobs_raymarch.json: a thin
// high-extinction shell and a narrow peak) at 512^2, each sampling
// approximation against the exact integrator's benchmark, through the
// harness's stages. The view-, grid- and tf-alignment labels of
// these cases are not asserted: the harness's masks are drawn from tet meshes
// and are empty for a lattice (issue 19 takes view alignment); the test prints
// the scores it has.
#include <cstdio>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "analysis.h"
#include "exact/exact_integrator.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"
#include "vk/raymarch/approximations.h"
#include "vk/raymarch/raymarch_renderer.h"

namespace vkvr::harness {
namespace {

LoadedImage loaded(const ImageRGBA& image, const std::string& name) {
  LoadedImage l;
  l.file = name;
  for (int c = 0; c < 4; ++c) {
    cv::Mat plane(image.height, image.width, CV_32F);
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) plane.at<float>(y, x) = image.at(x, y)[c];
    l.planes.push_back(plane);
  }
  return l;
}

class RaymarchClassification : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    try {
      renderer = new raymarch::RaymarchRenderer();
    } catch (const std::exception&) {
      return;
    }
    spec = new Spec(loadSpec(std::filesystem::path(VKVR_SOURCE_DIR) / "tests/data/regression/blobs_raymarch.json"));
    spec->image.width = spec->image.height = 512;
    volumes = new std::vector<Volume>(loadVolumes(*spec));
    benchmark = new LoadedImage(loaded(renderExact(*spec, *volumes, ExactOptions{}), "exact"));
  }
  static void TearDownTestSuite() {
    delete benchmark;
    delete volumes;
    delete spec;
    delete renderer;
  }
  void SetUp() override {
    if (!renderer) GTEST_SKIP() << "no Vulkan device (install mesa-vulkan-drivers)";
  }
  // The combined channel of the variant against the benchmark.
  static const ChannelAnalysis& classify(const std::string& settings, Comparison& keep) {
    const auto a = raymarch::parseApproximations(raymarch::splitApproximationList(settings));
    CompareOptions options;
    options.background = spec->background;
    keep = compareImages(loaded(renderer->render(*spec, *volumes, a).image, settings), *benchmark, options);
    const ChannelAnalysis& c = keep.channels[3];
    std::printf("%-30s dominant %-10s rms %.3g  M_noise %.3g  M_bias_overall %.3g  M_struc %.3g\n", settings.c_str(),
                c.verdict.dominant.c_str(), c.aggregate.rms, c.M_noise, c.bias.M_bias_overall, c.structured.M_struc);
    return c;
  }
  static raymarch::RaymarchRenderer* renderer;
  static Spec* spec;
  static std::vector<Volume>* volumes;
  static LoadedImage* benchmark;
};
raymarch::RaymarchRenderer* RaymarchClassification::renderer = nullptr;
Spec* RaymarchClassification::spec = nullptr;
std::vector<Volume>* RaymarchClassification::volumes = nullptr;
LoadedImage* RaymarchClassification::benchmark = nullptr;

// Fixed steps on view planes: shells of constant depth (wood grain) are
// structured difference.
TEST_F(RaymarchClassification, ViewPlaneStepsAreStructured) {
  Comparison c;
  EXPECT_EQ(classify("step=1vox,origin=view_planes", c).verdict.dominant, "structured");
}

// The same step jittered per pixel by blue noise: noise dominant, and a
// smaller RMS than the unjittered march (from the entry, as VTK).
TEST_F(RaymarchClassification, BlueJitterTurnsTheErrorIntoSmallerNoise) {
  Comparison c0, c1;
  const double plain = classify("step=1vox", c0).aggregate.rms;
  const ChannelAnalysis& blue = classify("step=1vox,jitter=blue", c1);
  EXPECT_EQ(blue.verdict.dominant, "noise");
  EXPECT_LT(blue.aggregate.rms, plain);
}

// Nearest samples: voxel staircases, structured.
TEST_F(RaymarchClassification, NearestSamplesAreStructured) {
  Comparison c;
  EXPECT_EQ(classify("step=0.25vox,filter=nearest", c).verdict.dominant, "structured");
}

// A 64-entry table misses the narrow peak: structured where the peak's shell is.
TEST_F(RaymarchClassification, CoarseTableMissesThePeakAsStructure) {
  Comparison c;
  const ChannelAnalysis& a = classify("tf_table=64", c);
  EXPECT_EQ(a.verdict.dominant, "structured");
  EXPECT_GT(a.aggregate.max, 0.1);  // the peak's light (extinction 40) missing, not round-off
}

// 8-bit storage of a float field: quantised scalars terrace the smooth
// field; measured structured at 512^2 (noise at 128^2: tests/thresholds.json).
TEST_F(RaymarchClassification, EightBitStorageIsMeasured) {
  Comparison c;
  const ChannelAnalysis& a = classify("volume=r8", c);
  EXPECT_EQ(a.verdict.dominant, "structured");
  EXPECT_GT(a.aggregate.rms, 1e-4);
  EXPECT_LT(a.aggregate.rms, 1e-2);
}

}  // namespace
}  // namespace vkvr::harness
