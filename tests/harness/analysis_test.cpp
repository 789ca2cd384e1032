// The paper's demonstration (Williams & Uselton 1996, Figures 1-5): add pure
// noise, pure bias and pure structured blobs to a smooth benchmark image, each
// scaled to the same RMS difference 0.044, and check that the harness puts
// each into its own class, recovers the bias and counts the blobs; then add
// all three at once and check the sum decomposes into roughly those parts.
#include "analysis.h"

#include <gtest/gtest.h>

#include <random>

#include "test_images.h"

using namespace vkvr::harness;

namespace {

constexpr double kRms = 0.044;
constexpr int kW = 320, kH = 256, kBlobs = 7;

LoadedImage rgb(const std::array<cv::Mat, 3>& c, const std::string& name) {
  LoadedImage l;
  l.file = name;
  l.planes = {c[0], c[1], c[2], cv::Mat(c[0].size(), CV_32F, cv::Scalar(1))};
  return l;
}

// Scales `error` (zero off the mask) so that its RMS over the mask is kRms.
cv::Mat scaledTo(cv::Mat error, const cv::Mat& mask) {
  const double rms = cv::norm(error, cv::NORM_L2, mask) / std::sqrt(double(cv::countNonZero(mask)));
  return error * (kRms / rms);
}

struct Demo {
  std::array<cv::Mat, 3> benchmark;
  cv::Mat mask;
  cv::Mat noise, bias, blobs;  // one error image, shared by the channels
};

Demo makeDemo() {
  Demo d;
  // Three channels with different gradients, as in a coloured volume rendering.
  for (int k = 0; k < 3; ++k) d.benchmark[size_t(k)] = vkvr::harness::testing::smoothBenchmark(kW, kH, 1.3 * k) * (1.0 - 0.15 * k);
  d.mask = d.benchmark[0] > 0;
  std::mt19937 rng(1996);
  std::normal_distribution<float> g(0.0f, 1.0f);
  cv::Mat noise = cv::Mat::zeros(kH, kW, CV_32F);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (d.mask.at<uchar>(y, x)) noise.at<float>(y, x) = g(rng);
  d.noise = scaledTo(noise, d.mask);
  cv::Mat bias = cv::Mat::zeros(kH, kW, CV_32F);
  bias.setTo(1.0, d.mask);
  d.bias = scaledTo(bias, d.mask);
  // Bright and dark spots well inside the non-background region, apart from each other.
  cv::Mat blobs = cv::Mat::zeros(kH, kW, CV_32F);
  const cv::Point centres[kBlobs] = {{90, 90}, {160, 70}, {230, 95}, {110, 160}, {180, 140}, {240, 170}, {150, 200}};
  for (int i = 0; i < kBlobs; ++i) cv::circle(blobs, centres[i], 9, i % 2 ? -1.0 : 1.0, cv::FILLED);
  d.blobs = scaledTo(blobs, d.mask);
  return d;
}

Comparison run(const Demo& d, const cv::Mat& error) {
  std::array<cv::Mat, 3> a;
  for (int k = 0; k < 3; ++k) a[size_t(k)] = d.benchmark[size_t(k)] + error;
  return compareImages(rgb(a, "A"), rgb(d.benchmark, "B"), CompareOptions{});
}

const BlobLevel& level(const ChannelAnalysis& c, double threshold) {
  for (const BlobLevel& l : c.blobs)
    if (l.threshold == threshold) return l;
  throw std::runtime_error("no such threshold");
}

class PaperDemonstration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    demo = new Demo(makeDemo());
    noise = new Comparison(run(*demo, demo->noise));
    bias = new Comparison(run(*demo, demo->bias));
    blobs = new Comparison(run(*demo, demo->blobs));
    all = new Comparison(run(*demo, demo->noise + demo->bias + demo->blobs));
  }
  static void TearDownTestSuite() {
    delete demo, delete noise, delete bias, delete blobs, delete all;
  }
  static Demo* demo;
  static Comparison *noise, *bias, *blobs, *all;
};
Demo* PaperDemonstration::demo = nullptr;
Comparison *PaperDemonstration::noise = nullptr, *PaperDemonstration::bias = nullptr,
           *PaperDemonstration::blobs = nullptr, *PaperDemonstration::all = nullptr;

// The blob amplitude: well above the noise left in NF, below all blob pixels.
double blobThreshold() { return 0.1; }

}  // namespace

TEST_F(PaperDemonstration, EachErrorHasTheSameRmsDifference) {
  for (const Comparison* c : {noise, bias, blobs})
    for (const ChannelAnalysis& ch : c->channels) EXPECT_NEAR(kRms, ch.aggregate.rms, 1e-4) << ch.name;
}

TEST_F(PaperDemonstration, PureNoiseIsNoise) {
  for (const ChannelAnalysis& ch : noise->channels) {
    EXPECT_EQ("noise", ch.verdict.dominant) << ch.name;
    EXPECT_GT(ch.verdict.noise, 0.5) << ch.name;
    EXPECT_NEAR(0.0, ch.bias.M_bias, 0.1 * kRms) << ch.name;
    EXPECT_EQ(0, level(ch, blobThreshold()).count) << ch.name;
    // Gaussian noise: the noise image is close to normal, far from uniform.
    EXPECT_LT(ch.noiseDistribution.ks_normal, ch.noiseDistribution.ks_uniform) << ch.name;
  }
}

TEST_F(PaperDemonstration, PureBiasIsBiasRecoveredWithinTenPercent) {
  for (const ChannelAnalysis& ch : bias->channels) {
    EXPECT_EQ("bias", ch.verdict.dominant) << ch.name;
    EXPECT_NEAR(kRms, ch.bias.M_bias, 0.1 * kRms) << ch.name;
    EXPECT_NEAR(kRms, ch.bias.M_bias2, 0.1 * kRms) << ch.name;
    EXPECT_NEAR(kRms * double(bias->nonbackgroundPixels), ch.bias.M_bias_overall,
                0.1 * kRms * double(bias->nonbackgroundPixels));
    EXPECT_EQ(0, level(ch, blobThreshold()).count) << ch.name;
  }
}

TEST_F(PaperDemonstration, PureBlobsAreStructuredAndCounted) {
  for (const ChannelAnalysis& ch : blobs->channels) {
    EXPECT_EQ("structured", ch.verdict.dominant) << ch.name;
    EXPECT_GT(ch.verdict.structured, 0.5) << ch.name;
    EXPECT_EQ(kBlobs, level(ch, blobThreshold()).count) << ch.name;
  }
}

TEST_F(PaperDemonstration, TheSumDecomposesIntoTheParts) {
  for (size_t k = 0; k < 4; ++k) {
    const ChannelAnalysis& s = all->channels[k];
    const double mNoise = noise->channels[k].M_noise + bias->channels[k].M_noise + blobs->channels[k].M_noise;
    const double mStruc = blobs->channels[k].structured.M_struc;
    EXPECT_NEAR(mNoise, s.M_noise, 0.15 * mNoise) << s.name;
    EXPECT_NEAR(kRms, s.bias.M_bias, 0.1 * kRms) << s.name;
    EXPECT_EQ(kBlobs, level(s, blobThreshold()).count) << s.name;
    // The sum's structured part holds the blobs plus the noise that the
    // filter leaves in NF (as the pure-noise case shows).
    const double residual = noise->channels[k].structured.M_struc;
    EXPECT_GT(s.structured.M_struc, 0.8 * mStruc) << s.name;
    EXPECT_LT(s.structured.M_struc, 1.2 * (mStruc + residual)) << s.name;
    std::printf("%-8s sum: M_noise %.1f (parts %.1f)  M_bias %.4f  M_struc %.1f (blobs %.1f + residual %.1f)  %s\n",
                s.name.c_str(), s.M_noise, mNoise, s.bias.M_bias, s.structured.M_struc, mStruc, residual,
                s.verdict.dominant.c_str());
  }
}
