// No half-written results, checked on the real binary: inotify records every
// file event in the run folder while `formsim run` writes it. Every output must be created as
// "<name>.partial" and only renamed to <name>; summary.json must be the last name to appear;
// an existing run is never overwritten without --force.

#include <gtest/gtest.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/subprocess.hpp"

namespace formsim::reliability {
namespace {

namespace fs = std::filesystem;

struct FileEvent {
  enum Kind { kCreate, kMovedTo, kDelete } kind;
  std::string name;
};

std::string ToString(const std::vector<FileEvent>& events) {
  std::string s;
  for (const FileEvent& e : events) {
    s += e.kind == FileEvent::kCreate ? "  create " : e.kind == FileEvent::kMovedTo ? "  rename-to " : "  delete ";
    s += e.name + "\n";
  }
  return s;
}

/// Watches one folder for creations, renames into it and deletions.
class FolderWatch {
 public:
  explicit FolderWatch(const std::string& dir) : fd_(::inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {
    if (fd_ < 0) throw std::runtime_error("inotify_init1 failed");
    if (::inotify_add_watch(fd_, dir.c_str(), IN_CREATE | IN_MOVED_TO | IN_DELETE) < 0) {
      throw std::runtime_error("inotify_add_watch " + dir + " failed");
    }
  }
  ~FolderWatch() { ::close(fd_); }

  /// Events so far, in order.
  std::vector<FileEvent> Drain() {
    std::vector<FileEvent> events;
    alignas(inotify_event) char buf[64 * 1024];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof(buf));
      if (n <= 0) break;
      for (char* p = buf; p < buf + n;) {
        const auto* e = reinterpret_cast<const inotify_event*>(p);
        const std::string name = e->len > 0 ? e->name : "";
        if (e->mask & IN_Q_OVERFLOW) throw std::runtime_error("inotify queue overflow");
        if (e->mask & IN_CREATE) events.push_back({FileEvent::kCreate, name});
        if (e->mask & IN_MOVED_TO) events.push_back({FileEvent::kMovedTo, name});
        if (e->mask & IN_DELETE) events.push_back({FileEvent::kDelete, name});
        p += sizeof(inotify_event) + e->len;
      }
    }
    return events;
  }

 private:
  int fd_;
};

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// The temporary name a final file @p name is written under: "<name>.partial", by formsim's
/// AtomicFile, ffmpeg and the plot scripts alike (so that --force sweeps every leftover).
bool IsTemporaryNameOf(const std::string& temp, const std::string& name) {
  return temp == name + ".partial";
}

/// The file rules every run folder must obey, whatever the run's outcome: nothing is created
/// under a final name, and every final name appears by renaming its temporary file.
void ExpectAtomicWrites(const std::vector<FileEvent>& events) {
  std::set<std::string> temporaries;
  for (const FileEvent& e : events) {
    if (e.kind == FileEvent::kCreate) {
      EXPECT_TRUE(EndsWith(e.name, ".partial"))
          << e.name << " was created under its final name; events:\n" << ToString(events);
      temporaries.insert(e.name);
    } else if (e.kind == FileEvent::kMovedTo) {
      const bool from_temporary = std::any_of(
          temporaries.begin(), temporaries.end(),
          [&](const std::string& t) { return IsTemporaryNameOf(t, e.name); });
      EXPECT_TRUE(from_temporary) << e.name << " appeared without being written under a "
                                  << "temporary name first; events:\n" << ToString(events);
    }
  }
}

class RunOutputsTest : public ::testing::Test {
 protected:
  TempDir tmp_{"run-outputs"};
  TempDir capture_{"run-outputs-capture"};
  std::string out_ = tmp_ / "run";
};

TEST_F(RunOutputsTest, EveryFileIsRenamedIntoPlaceAndSummaryComesLast) {
  fs::create_directory(out_);  // an empty folder may be used without --force
  FolderWatch watch(out_);
  const ProcessResult r =
      RunFormsim({"run", "--out", out_, "--no-plots", "--set", "duration_s=20"}, capture_.path());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const std::vector<FileEvent> events = watch.Drain();
  ExpectAtomicWrites(events);

  std::vector<std::string> renamed;
  for (const FileEvent& e : events) {
    if (e.kind == FileEvent::kMovedTo) renamed.push_back(e.name);
  }
  ASSERT_FALSE(renamed.empty()) << ToString(events);
  EXPECT_EQ(renamed.back(), "summary.json") << ToString(events);
  EXPECT_EQ(std::count(renamed.begin(), renamed.end(), "summary.json"), 1);

  // What summary.json lists is what is there, and nothing else is left behind.
  const nlohmann::json summary = nlohmann::json::parse(ReadText(out_ + "/summary.json"));
  std::set<std::string> listed(summary["files"].begin(), summary["files"].end());
  std::set<std::string> present;
  for (const auto& e : fs::directory_iterator(out_)) present.insert(e.path().filename().string());
  EXPECT_EQ(listed, present);
  EXPECT_EQ(summary["status"], "completed");
}

// With figures, the plot step reads a temporary summary.draft.json: it must be gone before
// summary.json appears, and summary.json must still be last. (The exit status is not checked:
// a figure that fails is a warning, and the figures are another test's business.)
TEST_F(RunOutputsTest, DraftSummaryOfThePlotStepIsGoneBeforeTheSummaryAppears) {
  fs::create_directory(out_);
  FolderWatch watch(out_);
  const ProcessResult r = RunFormsim({"run", "--out", out_, "--set", "duration_s=20"}, capture_.path());
  ASSERT_TRUE(r.exit_status == 0 || r.exit_status == 1) << r.err;
  const std::vector<FileEvent> events = watch.Drain();
  ExpectAtomicWrites(events);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().kind, FileEvent::kMovedTo) << ToString(events);
  EXPECT_EQ(events.back().name, "summary.json") << ToString(events);
  EXPECT_FALSE(fs::exists(out_ + "/summary.draft.json"));
  for (const auto& e : fs::directory_iterator(out_)) {
    EXPECT_FALSE(EndsWith(e.path().string(), ".partial")) << e.path();
  }
}

TEST_F(RunOutputsTest, ExistingRunIsKeptWithoutForce) {
  ASSERT_EQ(RunFormsim({"run", "--out", out_, "--no-plots", "--set", "duration_s=5"}, capture_.path())
                .exit_status,
            0);
  const std::string before = ReadText(out_ + "/summary.json");
  const ProcessResult r = RunFormsim(
      {"run", "--out", out_, "--no-plots", "--set", "duration_s=7"}, capture_.path());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("--out " + out_ + ": the folder exists and is not empty"), std::string::npos)
      << r.err;
  EXPECT_EQ(ReadText(out_ + "/summary.json"), before) << "the earlier run was touched";
}

// --force replaces the earlier run: its summary goes first (so the folder never looks complete
// with old results), its outputs are replaced, and files that are not formsim's stay.
TEST_F(RunOutputsTest, ForceReplacesTheEarlierRunAndKeepsOtherFiles) {
  ASSERT_EQ(RunFormsim({"run", "--out", out_, "--no-plots", "--set", "duration_s=5"}, capture_.path())
                .exit_status,
            0);
  WriteText(out_ + "/notes.txt", "mine\n");
  WriteText(out_ + "/timeseries.csv.partial", "left by a killed run\n");
  WriteText(out_ + "/trajectories.png.partial", "left by a killed plot script\n");
  FolderWatch watch(out_);
  const ProcessResult r = RunFormsim(
      {"run", "--out", out_, "--no-plots", "--force", "--set", "duration_s=7"}, capture_.path());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const std::vector<FileEvent> events = watch.Drain();
  ExpectAtomicWrites(events);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().kind, FileEvent::kDelete) << ToString(events);
  EXPECT_EQ(events.front().name, "summary.json") << ToString(events);
  EXPECT_EQ(events.back().name, "summary.json") << ToString(events);

  const nlohmann::json summary = nlohmann::json::parse(ReadText(out_ + "/summary.json"));
  EXPECT_DOUBLE_EQ(summary["sim_time_s"].get<double>(), 7.0);
  EXPECT_EQ(ReadText(out_ + "/notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(out_ + "/timeseries.csv.partial"));
  EXPECT_FALSE(fs::exists(out_ + "/trajectories.png.partial"));
}

}  // namespace
}  // namespace formsim::reliability
