// Failure behaviour of the vkvr CLI and libraries on bad input and hostile
// conditions (docs/reliability.md): every case ends in a located message and
// exit status 2, or a refusal before the expensive work, and never a
// half-written output.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "image/image.h"
#include "mesh/readers.h"
#include "reliability/reliability_util.h"
#include "spec/spec.h"
#include "util/error.h"

namespace vkvr::test {
namespace {

using Failure = Scratch;

const fs::path kMixedVtk = fs::path(VKVR_TEST_DATA) / "mesh/mixed.vtk";

// ---- corrupt and truncated inputs -------------------------------------------

TEST_F(Failure, TruncatedMeshIsLocatedAndExits2) {
  const std::string full = readBytes(kMixedVtk);
  // Cut inside the CELLS block: the header promises more than the file holds.
  const fs::path mesh = path("truncated.vtk");
  writeBytes(mesh, full.substr(0, full.find("CELL_TYPES") - 10));
  expectLocatedError(runVkvr("info " + mesh.string()), mesh);
  const fs::path spec = writeSpec("spec.json", smallSpec(mesh));
  expectLocatedError(runVkvr("render " + spec.string() + " -o " + path("out.exr").string()), mesh);
  EXPECT_FALSE(fs::exists(path("out.exr")));
}

TEST_F(Failure, CorruptMeshTokenIsLocated) {
  std::string text = readBytes(kMixedVtk);
  text.replace(text.find("0.5 0.5 1.5"), 3, "0.x");
  const fs::path mesh = path("corrupt.vtk");
  writeBytes(mesh, text);
  const CliResult r = runVkvr("info " + mesh.string());
  expectLocatedError(r, mesh);
  EXPECT_NE(r.out.find("line 8"), std::string::npos) << r.out;  // the bad token's line
}

TEST_F(Failure, CorruptSpecIsLocatedAndExits2) {
  std::string text = smallSpec().dump(2);
  const fs::path truncated = path("truncated.json");
  writeBytes(truncated, text.substr(0, text.size() / 2));
  expectLocatedError(runVkvr("spec check " + truncated.string()), truncated);
  expectLocatedError(runVkvr("render " + truncated.string() + " -o " + path("o.exr").string()), truncated);

  nlohmann::json wrong = smallSpec();
  wrong["image"]["width"] = "wide";
  const fs::path typed = writeSpec("typed.json", wrong);
  const CliResult r = runVkvr("spec check " + typed.string());
  expectLocatedError(r, typed);
  EXPECT_NE(r.out.find("/image/width"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("o.exr")));
}

TEST_F(Failure, CorruptImageIsAnInputErrorNamingTheFile) {
  const fs::path good = path("good.exr");
  ImageRGBA img(8, 8);
  for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = float(i) / 256.0f;
  writeExr(good, img, {});
  const std::string bytes = readBytes(good);
  for (size_t cut : {size_t(4), size_t(40), bytes.size() / 2, bytes.size() - 8}) {
    const fs::path bad = path("cut" + std::to_string(cut) + ".exr");
    writeBytes(bad, bytes.substr(0, cut));
    try {
      (void)readExr(bad);
      ADD_FAILURE() << "a " << cut << "-byte EXR was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), bad.string());
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
  }
  std::string flipped = bytes;
  flipped[0] = 'x';  // not an EXR at all
  writeBytes(path("magic.exr"), flipped);
  EXPECT_THROW((void)readExr(path("magic.exr")), InputError);
#ifdef VKVR_HARNESS_CLI
  writeBytes(path("half.exr"), bytes.substr(0, bytes.size() / 2));
  const std::string cmd = std::string(VKVR_HARNESS_CLI) + " compare " + good.string() + " " +
                          path("half.exr").string() + " > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2) << cmd;
#endif
}

// ---- unwritable output --------------------------------------------------------

TEST_F(Failure, UnwritableOutputRefusedBeforeLoadingAnything) {
  // The mesh is garbage: if vkvr loaded it first, the message would name it.
  // Naming the output proves the check comes before any loading or rendering.
  writeBytes(path("missing.vtk"), "not a mesh\n");
  const fs::path spec = writeSpec("spec.json", smallSpec(path("missing.vtk")));
  const fs::path out = path("no/such/folder/out.exr");
  CliResult r = runVkvr("render " + spec.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(out.string()), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("missing.vtk"), std::string::npos) << r.out;

  if (::geteuid() != 0) {  // root ignores folder permissions
    fs::create_directories(path("ro"));
    fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
    r = runVkvr("render " + spec.string() + " -o " + path("ro/out.exr").string());
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find("not writable"), std::string::npos) << r.out;
  }
  fs::create_directories(path("folder.exr"));
  r = runVkvr("render " + spec.string() + " -o " + path("folder.exr").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.out.find("missing.vtk"), std::string::npos) << r.out;
  // The PNG preview path is checked as early as the EXR.
  r = runVkvr("render " + spec.string() + " -o " + path("out.exr").string() + " --png " + out.string() + ".png");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.out.find("missing.vtk"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("out.exr")));
}

// ---- absurd sizes: refused before allocation ---------------------------------

TEST_F(Failure, AbsurdImageSizeRefusedByLimitsMaxPixels) {
  nlohmann::json j = smallSpec();
  j["image"] = {{"width", 1000000}, {"height", 1000000}};
  const fs::path spec = writeSpec("huge.json", j);
  CliResult r = runVkvr("render " + spec.string() + " -o " + path("out.exr").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("limits.max_pixels"), std::string::npos) << r.out;
  // The same through the command-line override.
  r = runVkvr("render " + writeSpec("ok.json", smallSpec()).string() + " --width 100000 --height 100000 -o " +
              path("out.exr").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("max_pixels"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("out.exr")));

  // The limit is overridable both ways: lowered, it refuses a 32 x 32 image...
  j = smallSpec();
  j["limits"] = {{"max_pixels", 1000}};
  r = runVkvr("render " + writeSpec("low.json", j).string() + " -o " + path("out.exr").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("1024 pixels exceeds limits.max_pixels = 1000"), std::string::npos) << r.out;
  // ...raised to exactly the image size, it renders it.
  j["limits"] = {{"max_pixels", 1024}};
  r = runVkvr("render " + writeSpec("exact.json", j).string() + " --method exact -o " + path("out.exr").string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(path("out.exr")));
}

TEST_F(Failure, CellCountRefusedByLimitsMaxCells) {
  nlohmann::json j = smallSpec();
  j["limits"] = {{"max_cells", 11}};  // mixed.vtk splits into 12 tets
  CliResult r = runVkvr("render " + writeSpec("cells.json", j).string() + " -o " + path("out.exr").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("max_cells"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("out.exr")));
  j["limits"] = {{"max_cells", 12}};
  r = runVkvr("render " + writeSpec("cells12.json", j).string() + " --method exact -o " + path("out.exr").string());
  EXPECT_EQ(r.status, 0) << r.out;
}

TEST_F(Failure, AbsurdHeaderCountsRefusedBeforeAllocation) {
  // Headers promising billions of points or cells in a file of a few bytes
  // must be refused from the file size, not by trying to allocate (under
  // ASan an allocation of that size aborts the test; in Release it would be
  // bad_alloc, which is not an InputError).
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"points.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4000000000 float\n0 0 0\n"},
      {"cells.vtk",
       "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 1 float\n\0\0\0\0\0\0\0\0\0\0\0\0\n"
       "CELLS 2000000000 10000000000\n"},
      {"huge.off", "OFF\n3000000000 1 0\n0 0 0\n"},
      {"huge.inp", "2000000000 2000000000 1 0 0\n1 0 0 0\n"},
  };
  for (const auto& [name, text] : cases) {
    const fs::path file = path(name);
    writeBytes(file, text);
    const CliResult r = runVkvr("info " + file.string());
    EXPECT_EQ(r.status, 2) << name << ": " << r.out;
    EXPECT_NE(r.out.find(file.string()), std::string::npos) << r.out;
  }
}

// ---- interrupting a render ----------------------------------------------------

// Starts `vkvr render` of a large exact image, sends SIGINT while it renders,
// and returns the wait status.
int interruptRender(const fs::path& spec, const fs::path& out) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(VKVR_CLI, VKVR_CLI, "render", spec.c_str(), "--method", "exact", "--threads", "1", "-o", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "the render ended before it could be interrupted";
  ::kill(pid, SIGINT);
  ::waitpid(pid, &status, 0);
  return status;
}

TEST_F(Failure, InterruptedRenderLeavesNoFileOrThePreviousOne) {
  // 4096 x 4096 with 2 x 2 samples: 67 M rays, tens of seconds on one thread.
  nlohmann::json j = smallSpec(kMixedVtk, 4096);
  j["image"]["samples_per_pixel"] = 2;
  const fs::path spec = writeSpec("big.json", j);

  const fs::path fresh = path("fresh.exr");
  int st = interruptRender(spec, fresh);
  EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGINT) << "status " << st;
  EXPECT_FALSE(fs::exists(fresh));

  const fs::path previous = path("previous.exr");
  writeBytes(previous, "previous contents");
  st = interruptRender(spec, previous);
  EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGINT) << "status " << st;
  EXPECT_EQ(readBytes(previous), "previous contents");

  // No temporaries left beside the outputs.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir_)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"big.json", "previous.exr"}));
}

// ---- non-finite scalars ---------------------------------------------------------

TEST_F(Failure, NonFiniteScalarsCountedAndRefusedOrZeroed) {
  std::string text = readBytes(kMixedVtk);
  const std::string values = "0 1 3 2 3 4 6 5 5.5 2 4 4";
  text.replace(text.find(values), values.size(), "0 nan 3 2 inf 4 6 -inf 5.5 2 4 4");
  const fs::path mesh = path("nan.vtk");
  writeBytes(mesh, text);

  nlohmann::json j = smallSpec(mesh);
  CliResult r = runVkvr("render " + writeSpec("error.json", j).string() + " -o " + path("out.exr").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("3 of 12 values are NaN or Inf"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(mesh.string()), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("out.exr")));

  // "nonfinite": "zero" renders, and the result equals the mesh with zeros written in.
  j["dataset"]["grids"][0]["nonfinite"] = "zero";
  r = runVkvr("render " + writeSpec("zero.json", j).string() + " --method exact -o " + path("zero.exr").string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::string zeroed = readBytes(kMixedVtk);
  zeroed.replace(zeroed.find(values), values.size(), "0 0 3 2 0 4 6 0 5.5 2 4 4");
  writeBytes(path("zeroed.vtk"), zeroed);
  r = runVkvr("render " + writeSpec("ref.json", smallSpec(path("zeroed.vtk"))).string() + " --method exact -o " +
              path("ref.exr").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const ImageFile a = readExr(path("zero.exr")), b = readExr(path("ref.exr"));
  ASSERT_EQ(a.image.rgba.size(), b.image.rgba.size());
  EXPECT_EQ(a.image.rgba, b.image.rgba);
  bool allFinite = true;
  for (float v : a.image.rgba) allFinite = allFinite && std::isfinite(v);
  EXPECT_TRUE(allFinite);
}

// ---- no Vulkan device ---------------------------------------------------------

TEST_F(Failure, NoVulkanDeviceIsAClearErrorAndExactStillWorks) {
  const fs::path spec = writeSpec("spec.json", smallSpec());
  const std::string noIcd = "VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json";
  CliResult r = runVkvr("render " + spec.string() + " --method pt -o " + path("pt.exr").string(), noIcd);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("Vulkan"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("pt.exr")));

  r = runVkvr("render " + spec.string() + " --method exact -o " + path("exact.exr").string(), noIcd);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(readExr(path("exact.exr")).image.width, 32);
}

}  // namespace
}  // namespace vkvr::test
