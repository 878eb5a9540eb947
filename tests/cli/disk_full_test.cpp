// A full disk, on the real binary: `formsim run` and `formsim sweep` writing into a filesystem with
// no room (a 64 KiB tmpfs, where the machine lets the test mount one) or past a file-size limit
// (`ulimit -f 64`, always) end with exit status 1 and one message naming the file and the
// system's reason, and leave no file that claims to be complete: no summary.json, runs.csv or
// result.json, no timeseries.csv, and no "*.partial" left behind.
#include <gtest/gtest.h>

#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/subprocess.hpp"

namespace formsim::reliability {
namespace {

namespace fs = std::filesystem;

// The report's 400 s run writes a 2.9 MB timeseries.csv, far beyond 64 KiB; its resolved
// scenario (1 kB) fits.
const std::vector<std::string> kRun = {"run", "--no-plots"};

// Two runs of 100 s that keep their timeseries (about 0.7 MB each).
const char* kStudy =
    "name: tiny\n"
    "plants: [kinematic]\n"
    "set: {duration_s: 100}\n"
    "grid: {controller.gain: [0.01, 0.02]}\n"
    "keep: all\n";

/// formsim ARGS under `ulimit -f 64` (64 KiB) when @p limited, through /bin/sh.
ProcessResult RunLimited(const std::vector<std::string>& args, const std::string& capture,
                         bool limited) {
  std::vector<std::string> argv = {"/bin/sh", "-c",
                                   limited ? "ulimit -f 64 && exec \"$0\" \"$@\"" : "exec \"$0\" \"$@\"",
                                   FORMSIM_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  Subprocess child(argv, capture);
  return child.Wait();
}

/// Every file under @p dir, for failure messages.
std::string Listing(const fs::path& dir) {
  std::string s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) s += " " + e.path().string();
  return s;
}

void ExpectNothingClaimsToBeComplete(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(e.path().extension(), ".partial") << e.path();
    for (const char* complete : {"summary.json", "timeseries.csv", "runs.csv", "vehicles.csv",
                                 "result.json"}) {
      EXPECT_NE(name, complete) << e.path();
    }
  }
}

void ExpectFailure(const ProcessResult& r, const std::string& file, const std::string& reason) {
  EXPECT_EQ(r.term_signal, 0) << "killed by signal " << r.term_signal;
  EXPECT_EQ(r.exit_status, 1) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
}

TEST(DiskFull, RunPastAFileSizeLimitFailsWithAMessageAndNoCompleteFile) {
  TempDir tmp("fsize");
  TempDir capture("fsize-capture");
  std::vector<std::string> args = kRun;
  args.insert(args.end(), {"--out", tmp / "run"});
  const ProcessResult r = RunLimited(args, capture.path(), true);
  ExpectFailure(r, tmp / "run/timeseries.csv", "File too large");
  ExpectNothingClaimsToBeComplete(tmp.path());
}

TEST(DiskFull, SweepPastAFileSizeLimitFailsWithAMessageAndNoCompleteFile) {
  TempDir tmp("fsize-sweep");
  TempDir capture("fsize-sweep-capture");
  WriteText(tmp / "study.yaml", kStudy);
  const ProcessResult r = RunLimited(
      {"sweep", tmp / "study.yaml", "--out", tmp / "study", "--no-plots", "--jobs", "1"},
      capture.path(), true);
  ExpectFailure(r, "timeseries.csv", "File too large");
  ExpectNothingClaimsToBeComplete(tmp / "study");
}

/// A 64 KiB tmpfs mounted for the test (root and CAP_SYS_ADMIN needed), unmounted after.
class SmallTmpfs : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::mount("tmpfs", dir_.path().c_str(), "tmpfs", 0, "size=64k") != 0) {
      GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno)
                   << "): the file-size limit tests stand in for it";
    }
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount2(dir_.path().c_str(), MNT_DETACH);
  }
  TempDir dir_{"tmpfs"};
  TempDir capture_{"tmpfs-capture"};
  bool mounted_ = false;
};

TEST_F(SmallTmpfs, RunIntoAFullFilesystemFailsWithAMessageAndNoCompleteFile) {
  std::vector<std::string> args = kRun;
  args.insert(args.end(), {"--out", dir_ / "run"});
  const ProcessResult r = RunLimited(args, capture_.path(), false);
  // The file that found the disk full: timeseries.csv, or the resolved scenario when the first
  // blocks of the timeseries filled the disk before it was written (another thread writes it).
  ExpectFailure(r, dir_ / "run/", "No space left on device");
  ExpectNothingClaimsToBeComplete(dir_.path());
  // What the run made is gone, but perhaps its resolved scenario: the filesystem has its room.
  for (const auto& e : fs::recursive_directory_iterator(dir_.path())) {
    if (e.is_regular_file()) {
      EXPECT_EQ(e.path().filename(), "scenario.resolved.yaml") << Listing(dir_.path());
    }
  }
}

TEST_F(SmallTmpfs, SweepIntoAFullFilesystemFailsWithAMessageAndNoCompleteFile) {
  TempDir study_dir("tmpfs-study");  // the study file itself lives outside the small filesystem
  WriteText(study_dir / "study.yaml", kStudy);
  const ProcessResult r = RunLimited(
      {"sweep", study_dir / "study.yaml", "--out", dir_ / "study", "--no-plots", "--jobs", "1"},
      capture_.path(), false);
  ExpectFailure(r, dir_ / "study/runs/", "No space left on device");
  ExpectNothingClaimsToBeComplete(dir_.path());
}

}  // namespace
}  // namespace formsim::reliability
