// The alignment stage end to end on real renders at 512 x 512 (issue 19): the
// projected-tetrahedra renderer's approximations and VTK's mappers against
// the exact integrator, rendered at test time (vkvr CLI, tools/vtk_render.py)
// and compared with the harness pipeline. The measured figures are in
// docs/alignment.md ("Real renders").
#include "alignment_stage.h"

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "image_loading.h"

namespace vkvr::harness {
namespace {

namespace fs = std::filesystem;

constexpr int kSize = 512;

bool present(const Alignment& a, AlignmentLabel label) {
  return std::any_of(a.classes.begin(), a.classes.end(), [&](const ClassEvidence& c) { return c.label == label; });
}

class RealRenders : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir = fs::temp_directory_path() / ("vkvr_alignment_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  static void TearDownTestSuite() { fs::remove_all(dir); }

  static fs::path spx() { return fs::path(VKVR_SOURCE_DIR) / "specs" / "spx.json"; }
  static fs::path bluntFin() { return fs::path(VKVR_SOURCE_DIR) / "specs" / "bluntfin.json"; }
  // Its data lie in the shared data folder, not in the repository.
  static bool haveBluntFin() { return fs::exists(fs::path(VKVR_SHARED_DATA) / "bluntfin_plot3d" / "bluntfinxyz.bin"); }
  // Two Gaussian blobs in a 13^3 lattice (13,182 tets), an 8-point transfer
  // function, perspective, 512 x 512 (make_gaussian_cube.py).
  static fs::path gaussianCube() { return fs::path(VKVR_TEST_DATA) / "alignment" / "gaussian_cube.json"; }
  // tetraMesh (convex) with a notch cut out: non-convex.
  static fs::path notchedTetraMesh() { return fs::path(VKVR_TEST_DATA) / "alignment" / "tetramesh_notched.json"; }

  static bool run(const std::string& cmd, const std::string& name, std::string& log) {
    const fs::path logFile = dir / (name + ".log");
    const bool ok = std::system((cmd + " > " + logFile.string() + " 2>&1").c_str()) == 0;
    std::ifstream in(logFile);
    log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return ok;
  }
  static std::string stemOf(const fs::path& spec, const std::string& what) {
    std::string s = spec.stem().string() + "_" + what;
    for (char& c : s)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
  }
  // Renders with vkvr at 512 x 512 (once per name); empty on failure, with
  // skipReason set.
  static fs::path vkvrRender(const fs::path& spec, const std::string& method, const std::string& approx) {
    const fs::path out = dir / (stemOf(spec, method + "_" + approx) + ".exr");
    if (fs::exists(out)) return out;
    std::string log;
    const std::string cmd = std::string(VKVR_CLI) + " render " + spec.string() + " -o " + out.string() + " --method " +
                            method + (approx.empty() ? "" : " --approx " + approx) + " --width " +
                            std::to_string(kSize) + " --height " + std::to_string(kSize);
    if (!run(cmd, stemOf(spec, method + "_" + approx), log)) {
      skipReason = "vkvr render cannot run here: " + log;
      return {};
    }
    return out;
  }
  // Renders a 512 x 512 spec with VTK (tools/vtk_render.py); empty with
  // skipReason set when VTK or a display cannot be had.
  static fs::path vtkRender(const fs::path& spec, const std::string& mapper, const std::string& integrator) {
    const fs::path out = dir / (stemOf(spec, "vtk_" + mapper + "_" + integrator) + ".exr");
    if (fs::exists(out)) return out;
    std::string log;
    const std::string cmd = "VKVR_CLI=" + std::string(VKVR_CLI) + " /usr/bin/python3 " + VKVR_SOURCE_DIR +
                            "/tools/vtk_render.py " + spec.string() + " -o " + out.string() + " --mapper " + mapper +
                            (integrator.empty() ? "" : " --integrator " + integrator);
    if (!run(cmd, stemOf(spec, "vtk_" + mapper), log)) {
      skipReason = "VTK cannot render here (python3-vtk9 and Xvfb): " + log;
      return {};
    }
    return out;
  }

  struct Result {
    Comparison comparison;
    Alignment combined;
  };
  static Result compare(const fs::path& a, const fs::path& b, const fs::path& specFile) {
    Spec spec = loadSpec(specFile);
    CompareOptions options;
    options.background = spec.background;
    Result r{compareImages(loadImage(a), loadImage(b), options), {}};
    r.combined = alignComparison(r.comparison, spec, loadVolumes(spec)).channels[3];
    const Alignment& al = r.combined;
    std::cout << "  " << a.filename().string() << ": label " << toString(al.label) << ", dominant "
              << r.comparison.channels[3].verdict.dominant;
    for (const ClassEvidence* c : {&al.grid, &al.tf, &al.view, &al.background})
      std::cout << " | " << toString(c->label) << " z " << c->z << " share " << c->share;
    std::cout << " | RMS(SD)/RMS(B) " << al.relativeRms << "\n";
    return r;
  }
  // vkvr's PT with `approx` against the exact integrator, both at 512 x 512.
  static Result pt(const fs::path& spec, const std::string& approx) {
    const fs::path exact = vkvrRender(spec, "exact", ""), image = vkvrRender(spec, "pt", approx);
    if (exact.empty() || image.empty()) return {};
    return compare(image, exact, spec);
  }

  // p turned by angle (radians) about centre.
  static glm::dvec2 turnedAbout(const glm::dvec2& p, const glm::dvec2& centre, double angle) {
    const glm::dvec2 d = p - centre;
    return centre + glm::dvec2(std::cos(angle) * d.x - std::sin(angle) * d.y, std::sin(angle) * d.x + std::cos(angle) * d.y);
  }
  // Motion k of kMotions: lines turned by 10-30 degrees about the image
  // centre and shifted by 5-15 px, which SD ignores (the line tests' null).
  static constexpr int kMotions = 24;
  static ImageSegments moved(const ImageSegments& lines, int k) {
    const double angle = (10.0 + 20.0 * ((k * 7) % 24) / 24.0) * (k % 2 ? 1 : -1) * M_PI / 180.0;
    const double shift = 5.0 + 10.0 * ((k * 5) % 24) / 24.0, direction = 2 * M_PI * k / 24.0;
    const glm::dvec2 centre(0.5 * kSize), offset = shift * glm::dvec2(std::cos(direction), std::sin(direction));
    ImageSegments out;
    for (ImageSegment s : lines) {
      for (glm::dvec2* p : {&s.a, &s.b}) *p = turnedAbout(*p, centre, angle) + offset;
      out.push_back(s);
    }
    return out;
  }

  static inline fs::path dir;
  static inline std::string skipReason;
};

TEST_F(RealRenders, AllExactIsNone) {
  // The PT renderer's float32 arithmetic against the exact integrator's
  // doubles: RMS(SD)/RMS(B) about 1e-6, below the 1e-5 floor. (Its float
  // differences do follow the projected edges, grid z up to 8: the floor,
  // not the tests, says none.)
  for (const fs::path& spec : {spx(), gaussianCube(), notchedTetraMesh()}) {
    const Result r = pt(spec, "");
    if (!skipReason.empty()) GTEST_SKIP() << skipReason;
    EXPECT_EQ(r.combined.label, AlignmentLabel::None) << spec;
    EXPECT_TRUE(r.combined.classes.empty()) << spec;
    EXPECT_LT(r.combined.relativeRms, AlignmentOptions().noneRelativeRms) << spec;
  }
}

TEST_F(RealRenders, GouraudOnSpxIsGridAligned) {
  // Shirley-Tuchman colour and opacity interpolated across each projected
  // triangle: its error bends on the projected edges (12,936 tets at 512 x
  // 512, edges within a few pixels of each other). Measured: grid z 19, the
  // sparse kink test.
  const Result r = pt(spx(), "integration=gouraud");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  EXPECT_TRUE(present(r.combined, AlignmentLabel::Grid));
  EXPECT_EQ(r.combined.label, AlignmentLabel::Grid);
}

TEST_F(RealRenders, GouraudOnTheBluntFinIsGridAligned) {
  // 224,759 tets at 512 x 512: projected edges several to a pixel, so one
  // line in three is measured (LineEvidenceOptions::maxSamples). Measured:
  // grid z 8.0.
  if (!haveBluntFin()) GTEST_SKIP() << "the blunt fin is not in " << VKVR_SHARED_DATA;
  const Result r = pt(bluntFin(), "integration=gouraud");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  EXPECT_TRUE(present(r.combined, AlignmentLabel::Grid));
}

TEST_F(RealRenders, CentroidSortOnSpxIsGridAligned) {
  // SPX is non-convex (its tets fill 0.69 of their convex hull): centroid
  // depth is no visibility order, and a pair drawn in the wrong order changes
  // the patch where their projections overlap, bounded by projected edges:
  // steps on them. Measured: grid z 10.
  const Result r = pt(spx(), "sort=centroid");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  EXPECT_GT(r.combined.relativeRms, AlignmentOptions().noneRelativeRms);
  EXPECT_TRUE(present(r.combined, AlignmentLabel::Grid));
}

TEST_F(RealRenders, PreClassificationIsTfAligned) {
  // tf=pre interpolates the corners' colours and extinctions without
  // splitting at breakpoints: in the Gaussian cube the error rings follow the
  // breakpoints' iso-contours. Measured: tf z 14 (kinks on the contours), the
  // label; grid also present (z 6.0, in B on the edges of the tets that hold a
  // breakpoint), with a smaller share.
  const Result r = pt(gaussianCube(), "tf=pre");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  EXPECT_TRUE(present(r.combined, AlignmentLabel::Tf));
  EXPECT_EQ(r.combined.label, AlignmentLabel::Tf);
}

TEST_F(RealRenders, AverageIsGridAndPreClassificationTfAlignedOnSpx) {
  // Issue 19's average -> grid and tf=pre -> tf on SPX at 512^2. Both errors
  // live in the tets whose scalars hold a breakpoint and shift the hue, so
  // they show on those tets' edges and in the colour channels, not in their
  // mean (docs/alignment.md: grid z 5.8, tf z 7.9; before, grid 0.4 and tf 4.7).
  const Result average = pt(spx(), "integration=average");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  EXPECT_TRUE(present(average.combined, AlignmentLabel::Grid));
  const Result pre = pt(spx(), "tf=pre");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  EXPECT_TRUE(present(pre.combined, AlignmentLabel::Tf));
}

TEST_F(RealRenders, AverageIsGridAlignedOnTheBluntFin) {
  // Issue 19's average -> grid on the blunt fin (224,759 tets) at 512^2. One
  // homogeneous piece per cell errs where the optical properties vary across
  // the cell, and its error bends on the cell's projected edges; on all edges
  // (one line in k measured, most of them less than a pixel apart) and on
  // the breakpoint cells' edges that is lost among the cells where SD is flat
  // (the tests' z <= 2.1 in every channel before the corrections). The edges of the most varying tets at
  // least 3 px wide in projection (varyingCellEdgeSegments, 451 lines) show
  // it: measured, R's sparse kink test z 8.7, grid z 8.2 after the
  // corrections. The same lines moved off the mesh (24 rigid motions) stay
  // under the threshold in every channel (measured: largest 2.6), and so do
  // they turned each about its tet's projected centroid by 30 to 150 degrees,
  // lines over the same high-|SD| cells but off their edges (measured, largest
  // over 7 angles: R 2.1, G 1.9, B 2.0, combined 2.1; on the true edges 8.7,
  // 4.9, 8.5, 8.5 before the corrections): the edges, not the region.
  if (!haveBluntFin()) GTEST_SKIP() << "the blunt fin is not in " << VKVR_SHARED_DATA;
  const Result r = pt(bluntFin(), "integration=average");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  EXPECT_TRUE(present(r.combined, AlignmentLabel::Grid));
  EXPECT_EQ(r.combined.gridLinesDeciding, Alignment::GridLines::VaryingCells);
  Spec spec = loadSpec(bluntFin());
  spec.image.width = spec.image.height = kSize;
  const AlignmentGeometry g = alignmentGeometry(spec, loadVolumes(spec), r.comparison.mask);
  ASSERT_FALSE(g.varyingEdges.empty());
  std::vector<cv::Mat> sd;
  for (const ChannelAnalysis& ch : r.comparison.channels) sd.push_back(ch.SD);
  LineEvidenceOptions options;
  options.motionSamples = 0;  // as classifyAlignment takes this set
  double largest = -HUGE_VAL;
  for (int k = 0; k < kMotions; ++k)
    for (const LineEvidence& e : lineEvidence(sd, g.region, g.region, moved(g.varyingEdges, k), options))
      largest = std::max({largest, e.kink.z, e.step.z, e.kink.sparseZ, e.step.sparseZ});
  std::cout << "  varying cells' edges moved: largest z " << largest << "\n";
  EXPECT_LT(largest, AlignmentOptions().zThreshold);
  // The local null: each tet's edges turned about its own projected centroid,
  // lines over the same cells (where |SD| is) but off their edges.
  std::vector<glm::dvec2> centroids;
  const ImageSegments edges = varyingCellEdgeSegments(Camera(spec.view, spec.image), loadVolumes(spec), spec.transfer_function,
                                                      16000, 3.0, &centroids);
  ASSERT_EQ(edges.size(), g.varyingEdges.size());
  const auto turned = [&](double degrees) {
    ImageSegments out = edges;
    for (size_t k = 0; k < out.size(); ++k)
      for (glm::dvec2* p : {&out[k].a, &out[k].b}) *p = turnedAbout(*p, centroids[k], degrees * M_PI / 180.0);
    return out;
  };
  const auto strongest = [](const LineEvidence& e) { return std::max({e.kink.z, e.step.z, e.kink.sparseZ, e.step.sparseZ}); };
  const std::vector<LineEvidence> truth = lineEvidence(sd, g.region, g.region, edges, options);
  std::vector<double> local(sd.size(), -HUGE_VAL);
  for (const double degrees : {30.0, 45.0, 60.0, 90.0, 120.0, 135.0, 150.0}) {
    const std::vector<LineEvidence> e = lineEvidence(sd, g.region, g.region, turned(degrees), options);
    for (size_t c = 0; c < sd.size(); ++c) local[c] = std::max(local[c], strongest(e[c]));
  }
  for (size_t c = 0; c < sd.size(); ++c) {
    std::cout << "  channel " << c << ": true edges z " << strongest(truth[c]) << ", turned about the cells' centroids"
              << " largest z " << local[c] << "\n";
    EXPECT_LT(local[c], AlignmentOptions().zThreshold) << c;
  }
  EXPECT_GT(strongest(truth[3]), AlignmentOptions().zThreshold);
}

TEST_F(RealRenders, VtkProjectedTetrahedraAreGridAndTfAligned) {
  // VTK 9.1's vtkProjectedTetrahedraMapper (Shirley-Tuchman averaging at the
  // thick vertex, colours at the vertices, 8-bit vertex colours and output) on
  // the Gaussian cube: streaks where lattice planes are seen edge-on (steps on
  // stacks of collinear edges) and rings on the breakpoint contours.
  // Measured: grid z 6.4, tf z 11.
  const fs::path exact = vkvrRender(gaussianCube(), "exact", ""), vtk = vtkRender(gaussianCube(), "projected", "");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  const Result r = compare(vtk, exact, gaussianCube());
  EXPECT_TRUE(present(r.combined, AlignmentLabel::Grid));
  EXPECT_TRUE(present(r.combined, AlignmentLabel::Tf));
}

TEST_F(RealRenders, VtkRayCasterIsBiasAndNotGridAligned) {
  // vtkUnstructuredGridVolumeRayCastMapper with its exact (linear) integrator
  // leaves mostly the 8-bit truncation of its output: a bias of -1/2 level.
  // Measured: bias share 0.56, grid z 1.2.
  const fs::path exact = vkvrRender(gaussianCube(), "exact", ""), vtk = vtkRender(gaussianCube(), "raycast", "linear");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  const Result r = compare(vtk, exact, gaussianCube());
  EXPECT_EQ(r.comparison.channels[3].verdict.dominant, "bias");
  EXPECT_FALSE(present(r.combined, AlignmentLabel::Grid));
  EXPECT_LT(r.combined.grid.z, AlignmentOptions().zThreshold);
}

TEST_F(RealRenders, LinesMovedOffTheMeshFindNothing) {
  // The calibration of the line tests on real structure: the projected edges
  // (all of them, those of the tets that hold a breakpoint and those of the
  // most varying tets) and the
  // iso-contours turned by 10-30 degrees and shifted by 5-15 px are lines
  // that SD (gouraud on SPX, grid z 19 on the true edges) ignores. Their z
  // stays below the threshold in all 24 motions, with spread about 1 (every
  // third motion under the sanitizers, which check the code paths).
  const Result r = pt(spx(), "integration=gouraud");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  Spec spec = loadSpec(spx());
  spec.image.width = spec.image.height = kSize;
  const AlignmentGeometry g = alignmentGeometry(spec, loadVolumes(spec), r.comparison.mask);
  const cv::Mat& sd = r.comparison.channels[3].SD;
  std::vector<double> zs;
#ifdef VKVR_SANITIZED
  constexpr int kEvery = 3;
#else
  constexpr int kEvery = 1;
#endif
  for (int k = 0; k < kMotions; k += kEvery)
    for (const ImageSegments* lines : {&g.edges, &g.breakpointEdges, &g.varyingEdges, &g.isoContours}) {
      const LineEvidence e = lineEvidence({sd}, g.region, g.region, moved(*lines, k))[0];
      for (double z : {e.kink.z, e.step.z, e.kink.sparseZ, e.step.sparseZ, e.kink.motionZ, e.step.motionZ}) zs.push_back(z);
    }
  double mean = 0.0, squares = 0.0, largest = -HUGE_VAL;
  for (double z : zs) mean += z, largest = std::max(largest, z);
  mean /= double(zs.size());
  for (double z : zs) squares += (z - mean) * (z - mean);
  const double spread = std::sqrt(squares / double(zs.size() - 1));
  std::cout << "  moved lines: z mean " << mean << ", spread " << spread << ", largest " << largest << " over "
            << zs.size() << "\n";
  EXPECT_LT(largest, AlignmentOptions().zThreshold);
  EXPECT_LT(std::abs(mean), 1.0);
  EXPECT_LT(spread, 2.0);
}

TEST_F(RealRenders, NoiseOrSmoothBlobsAddedToABenchmarkHaveNoClass) {
  // The null check: SPX's exact image with i.i.d. Gaussian noise (sigma 0.01)
  // or with 3 to 6 smooth Gaussian blobs (sigma 8 to 30 px, amplitude -0.05
  // to 0.05) added on its non-background pixels, 100 seeded trials each, at
  // the spec's 256 x 256 (the CI's budget; VKVR_NULL_CHECK_SIZE=512 runs it at
  // 512 x 512, bench/alignment_null.sh): no class present, in any channel, in
  // at least 99 of 100. Under the sanitizers (about 6x slower) 5 trials check
  // the code paths, all clean. VKVR_NULL_CHECK_SPEC names another spec with
  // a square window (bench/alignment_null.sh: a lattice's, for its
  // visibility-peak depth fields).
  const char* specVar = std::getenv("VKVR_NULL_CHECK_SPEC");
  const fs::path specPath = specVar ? fs::path(specVar) : spx();
  Spec spec = loadSpec(specPath);
  const char* sizeVar = std::getenv("VKVR_NULL_CHECK_SIZE");
  const int size = sizeVar ? std::atoi(sizeVar) : spec.image.width;
  ASSERT_GT(size, 0) << "VKVR_NULL_CHECK_SIZE=" << sizeVar;
  ASSERT_EQ(spec.view.right - spec.view.left, spec.view.top - spec.view.bottom) << specPath << ": a square window";
  spec.image.width = spec.image.height = size;
  std::string log;
  const fs::path exact = dir / (specPath.stem().string() + "_null_exact_" + std::to_string(size) + ".exr");
  if (!run(std::string(VKVR_CLI) + " render " + specPath.string() + " -o " + exact.string() + " --method exact --width " +
               std::to_string(size) + " --height " + std::to_string(size),
           "null_exact", log))
    GTEST_SKIP() << "vkvr render cannot run here: " << log;
  const LoadedImage b = loadImage(exact);
  CompareOptions options;
  options.background = spec.background;
  const cv::Mat inVolume = compareImages(b, b, options).mask;
  ASSERT_GT(cv::countNonZero(inVolume), 1000);
  const std::vector<Volume> volumes = loadVolumes(spec);
  const AlignmentGeometry g = alignmentGeometry(spec, volumes, inVolume);
#ifdef VKVR_SANITIZED
  constexpr unsigned kTrials = 5;
#else
  constexpr unsigned kTrials = 100;
#endif
  for (bool blobs : {false, true}) {
    unsigned clean = 0;
    ClassEvidence largest;  // the largest z of any class, present or not
    for (unsigned seed = 1; seed <= kTrials; ++seed) {
      std::mt19937 rng(seed);
      LoadedImage a = b;
      for (cv::Mat& plane : a.planes) plane = plane.clone();
      cv::Mat added = cv::Mat::zeros(inVolume.size(), CV_32F);
      if (blobs) {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const int count = 3 + int(rng() % 4);
        std::vector<cv::Point> inside;
        cv::findNonZero(inVolume, inside);
        for (int k = 0; k < count; ++k) {
          const cv::Point c = inside[rng() % inside.size()];
          const double sigma = 8.0 + 22.0 * u(rng), amplitude = 0.1 * u(rng) - 0.05;
          for (int j = 0; j < added.rows; ++j)
            for (int i = 0; i < added.cols; ++i)
              added.at<float>(j, i) += float(amplitude * std::exp(-((i - c.x) * (i - c.x) + (j - c.y) * (j - c.y)) /
                                                                 (2 * sigma * sigma)));
        }
      }
      for (int p = 0; p < 3; ++p) {
        cv::Mat noise = added.clone();
        if (!blobs) {
          std::normal_distribution<float> n(0.0f, 0.01f);
          for (int j = 0; j < noise.rows; ++j)
            for (int i = 0; i < noise.cols; ++i) noise.at<float>(j, i) = n(rng);
        }
        cv::Mat masked = cv::Mat::zeros(noise.size(), CV_32F);
        noise.copyTo(masked, inVolume);
        a.planes[size_t(p)] += masked;
      }
      const Comparison c = compareImages(a, b, options);
      std::vector<cv::Mat> sd;
      std::vector<double> rmsB;
      for (const ChannelAnalysis& ch : c.channels) {
        sd.push_back(ch.SD);
        rmsB.push_back(cv::norm(ch.b, cv::NORM_L2, c.mask) / std::sqrt(double(cv::countNonZero(c.mask))));
      }
      bool anyClass = false;
      std::vector<Alignment> channels = classifyAlignment(sd, g, rmsB);
      poolColourChannels(channels[3], {&channels[0], &channels[1], &channels[2]});
      for (const Alignment& al : channels) {
        anyClass |= !al.classes.empty();
        for (const ClassEvidence& c : al.classes)
          std::cout << "    seed " << seed << ": " << toString(c.label) << " present, z " << c.z << ", share " << c.share << "\n";
        for (const ClassEvidence* e : {&al.grid, &al.tf, &al.view, &al.background})
          if (e->z > largest.z) largest = *e;
      }
      clean += !anyClass;
    }
    std::cout << "  " << (blobs ? "smooth blobs" : "i.i.d. noise") << ": " << clean
              << " of " << kTrials << " trials with no class; largest z " << largest.z << " (" << toString(largest.label) << ", share "
              << largest.share << ")\n";
    EXPECT_GE(clean, kTrials - kTrials / 100) << (blobs ? "blobs" : "noise");
  }
}

#ifdef VKVR_HARNESS_CLI
TEST_F(RealRenders, CliWritesAlignmentJsonReportAndCells) {
  const Result r = pt(spx(), "integration=gouraud");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  const fs::path json = dir / "gouraud.json", cells = dir / "gouraud.vtu", report = dir / "report";
  const std::string cmd = std::string(VKVR_HARNESS_CLI) + " compare " +
                          vkvrRender(spx(), "pt", "integration=gouraud").string() + " " +
                          vkvrRender(spx(), "exact", "").string() + " --spec " + spx().string() + " --json " +
                          json.string() + " --cells-out " + cells.string() + " --report " + report.string() +
                          " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& alignment = j.at("channels").at("combined").at("structured").at("alignment");
  // The CLI's JSON carries what the library computed.
  EXPECT_EQ(alignment.at("label"), toString(r.combined.label));
  ASSERT_EQ(alignment.at("classes").size(), r.combined.classes.size());
  EXPECT_EQ(alignment.at("classes")[0].at("label"), "grid");
  EXPECT_DOUBLE_EQ(alignment.at("evidence").at("grid").at("z").get<double>(), r.combined.grid.z);
  int regions = 0;
  for (const auto& level : j.at("channels").at("combined").at("structured").at("blobs"))
    for (const auto& region : level.at("regions")) {
      ++regions;
      EXPECT_TRUE(region.contains("alignment"));
      EXPECT_GT(region.at("cells").at("count").get<int>(), 0);
    }
  EXPECT_GT(regions, 0);
  // The report (one page, pictures embedded): one picture per class present,
  // captioned with its z and share.
  std::ifstream page(report / "index.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  for (const ClassEvidence& c : r.combined.classes)
    EXPECT_NE(html.find(std::string("alt=\"") + toString(c.label) + ": z "), std::string::npos) << toString(c.label);
  // The viewer's overlays: the geometry, and the evidence of the grid class.
  for (const char* overlay : {"\"mesh edges\"", "\"breakpoint contours\"", "\"grid evidence\""})
    EXPECT_NE(html.find(overlay), std::string::npos) << overlay;
  std::ifstream vtu(cells);
  std::string first;
  std::getline(vtu, first);
  EXPECT_EQ(first, "<?xml version=\"1.0\"?>");
}
#endif

}  // namespace
}  // namespace vkvr::harness
