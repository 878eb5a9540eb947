// `formsim run --video/--frames/--still` end to end: the real binary, OSMesa, ffmpeg and ffprobe.

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "cli/subprocess.hpp"
#include "formsim/render/ffmpeg_encoder.hpp"

namespace formsim {
namespace {

namespace fs = std::filesystem;
using reliability::ProcessResult;
using reliability::RunFormsim;
using reliability::Subprocess;
using reliability::TempDir;

// Sets an environment variable for one scope (the children spawned inherit it).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// ffprobe's view of the first video stream: codec_name, width, height, nb_read_frames, ...
std::map<std::string, std::string> Probe(const std::string& video, const TempDir& tmp) {
  const std::optional<std::string> ffprobe = FindExecutable("ffprobe");
  if (!ffprobe) return {};
  Subprocess child({*ffprobe, "-v", "error", "-select_streams", "v:0", "-count_frames",
                    "-show_entries", "stream=codec_name,width,height,nb_read_frames,pix_fmt",
                    "-of", "default=noprint_wrappers=1", video},
                   tmp.path().string());
  const ProcessResult r = child.Wait();
  std::map<std::string, std::string> fields;
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t eq = line.find('=');
    if (eq != std::string::npos) fields[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return fields;
}

std::string Describe(const ProcessResult& r) {
  return "exit " + std::to_string(r.exit_status) + ", stderr:\n" + r.err;
}

// 4 s at 10 frames per simulated second: frames at t = 0, 0.1, ..., 4.0.
const std::vector<std::string> kShortRun = {"run", "--no-plots", "--set", "duration_s=4",
                                            "--resolution", "320x240", "--fps", "10", "--speed", "1"};
constexpr int kShortRunFrames = 41;

std::vector<std::string> With(std::vector<std::string> base, const std::vector<std::string>& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

TEST(VideoCliTest, ShortRunGivesAnH264VideoOfTheRequestedSizeAndFrameCount) {
  ASSERT_TRUE(FindExecutable("ffmpeg") && FindExecutable("ffprobe")) << "ffmpeg and ffprobe are needed (scripts/install-deps.sh)";
  TempDir tmp("video");
  const std::string video = tmp / "run.mp4", still = tmp / "last.png", frames = tmp / "frames";
  const ProcessResult r = RunFormsim(
      With(kShortRun, {"--out", tmp / "out", "--video", video, "--still", still, "--frames", frames}),
      tmp.path().string());
  ASSERT_EQ(r.exit_status, 0) << Describe(r);
  const auto probe = Probe(video, tmp);
  EXPECT_EQ(probe.count("codec_name") ? probe.at("codec_name") : "", "h264");
  EXPECT_EQ(probe.count("pix_fmt") ? probe.at("pix_fmt") : "", "yuv420p");
  EXPECT_EQ(probe.count("width") ? probe.at("width") : "", "320");
  EXPECT_EQ(probe.count("height") ? probe.at("height") : "", "240");
  EXPECT_EQ(probe.count("nb_read_frames") ? probe.at("nb_read_frames") : "", std::to_string(kShortRunFrames));
  EXPECT_TRUE(fs::exists(still));
  EXPECT_TRUE(fs::exists(fs::path(frames) / "frame_000000.png"));
  EXPECT_TRUE(fs::exists(fs::path(frames) / "frame_000040.png"));
  EXPECT_FALSE(fs::exists(fs::path(frames) / "frame_000041.png"));
  EXPECT_FALSE(fs::exists(video + ".partial"));
  EXPECT_TRUE(fs::exists(tmp / "out/summary.json"));
}

TEST(VideoCliTest, DynamicPlantWithKinematicGhostsRenders) {
  TempDir tmp("video-dyn");
  const std::string still = tmp / "last.png";
  const ProcessResult r = RunFormsim({"run", "--no-plots", "--plant", "dynamic", "--set", "duration_s=2",
                                      "--resolution", "320x240", "--fps", "5", "--speed", "1", "--ghost",
                                      "kinematic", "--camera", "chase", "--still", still, "--out", tmp / "out"},
                                     tmp.path().string());
  ASSERT_EQ(r.exit_status, 0) << Describe(r);
  EXPECT_TRUE(fs::exists(still));
}

TEST(VideoCliTest, MissingFfmpegIsAnErrorBeforeTheRun) {
  TempDir tmp("video-noffmpeg");
  fs::create_directories(tmp / "empty-bin");
  ProcessResult r;
  {
    ScopedEnv path("PATH", tmp / "empty-bin");
    r = RunFormsim(With(kShortRun, {"--out", tmp / "out", "--video", tmp / "run.mp4"}), tmp.path().string());
  }
  EXPECT_EQ(r.exit_status, 2) << Describe(r);
  EXPECT_NE(r.err.find("ffmpeg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--video"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out")) << "a run folder was created";
  EXPECT_FALSE(fs::exists(tmp / "run.mp4"));
}

// compare makes the same check before its first (kinematic) run, not when the dynamic run that
// records the video starts: nothing of the comparison may be written.
TEST(VideoCliTest, CompareWithMissingFfmpegIsAnErrorBeforeTheFirstRun) {
  TempDir tmp("video-compare-noffmpeg");
  fs::create_directories(tmp / "empty-bin");
  ProcessResult r;
  {
    ScopedEnv path("PATH", tmp / "empty-bin");
    r = RunFormsim({"compare", "--no-plots", "--set", "duration_s=1", "--out", tmp / "out",
                    "--video", tmp / "compare.mp4"},
                   tmp.path().string());
  }
  EXPECT_EQ(r.exit_status, 2) << Describe(r);
  EXPECT_EQ(r.err, "formsim: --video: the ffmpeg program is not on PATH (install ffmpeg, or use "
                   "--frames)\n");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(tmp / "out")) << "the comparison folder (or its kinematic run) was written";
  EXPECT_FALSE(fs::exists(tmp / "compare.mp4"));
}

TEST(VideoCliTest, UnwritableVideoPathIsAnErrorBeforeTheRun) {
  TempDir tmp("video-unwritable");
  const ProcessResult r = RunFormsim(
      With(kShortRun, {"--out", tmp / "out", "--video", tmp / "no-such-folder/run.mp4"}), tmp.path().string());
  EXPECT_EQ(r.exit_status, 2) << Describe(r);
  EXPECT_NE(r.err.find("--video"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(VideoCliTest, UnknownCameraIsAnErrorBeforeTheRun) {
  TempDir tmp("video-camera");
  const ProcessResult r = RunFormsim(
      With(kShortRun, {"--out", tmp / "out", "--still", tmp / "s.png", "--camera", "nadir"}), tmp.path().string());
  EXPECT_EQ(r.exit_status, 2) << Describe(r);
  EXPECT_NE(r.err.find("--camera nadir"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(VideoCliTest, EncoderNiceReachesTheEncodersProcess) {
  TempDir tmp("video-nice");
  // An "ffmpeg" that takes every frame, then notes its own niceness (field 19 of its stat; it is
  // set right after the spawn, long before the input ends) and writes an empty video.
  fs::create_directories(tmp / "bin");
  reliability::WriteText(tmp / "bin/ffmpeg",
                         "#!/bin/sh\n/bin/cat > /dev/null\n"
                         "/usr/bin/cut -d' ' -f19 /proc/$$/stat > " + (tmp / "nice.txt") + "\n"
                         "for a; do last=$a; done\n: > \"$last\"\n");
  ::chmod((tmp / "bin/ffmpeg").c_str(), 0755);
  errno = 0;
  const int own = ::getpriority(PRIO_PROCESS, 0);
  ASSERT_EQ(errno, 0);
  ProcessResult r;
  {
    ScopedEnv path("PATH", tmp / "bin");
    r = RunFormsim(With(kShortRun, {"--out", tmp / "out", "--video", tmp / "run.mp4", "--encoder-nice", "7"}),
                   tmp.path().string());
  }
  ASSERT_EQ(r.exit_status, 0) << Describe(r);
  EXPECT_EQ(reliability::ReadText(tmp / "nice.txt"), std::to_string(std::min(19, own + 7)) + "\n");
  EXPECT_TRUE(fs::exists(tmp / "run.mp4"));
}

TEST(VideoCliTest, FfmpegDyingMidRunIsReportedAndTheRunsOutputsStay) {
  TempDir tmp("video-epipe");
  // An "ffmpeg" that reads six frames' worth of bytes (320x240 yuv420p) and quits with a message.
  fs::create_directories(tmp / "bin");
  reliability::WriteText(tmp / "bin/ffmpeg",
                         "#!/bin/sh\n/usr/bin/head -c 700000 > /dev/null\n"
                         "echo 'fake ffmpeg: giving up' >&2\nexit 1\n");
  ::chmod((tmp / "bin/ffmpeg").c_str(), 0755);
  ProcessResult r;
  {
    ScopedEnv path("PATH", tmp / "bin");
    r = RunFormsim(With(kShortRun, {"--out", tmp / "out", "--video", tmp / "run.mp4"}), tmp.path().string());
  }
  EXPECT_NE(r.exit_status, 0) << Describe(r);
  EXPECT_NE(r.err.find("ffmpeg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("giving up"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(tmp / "out/summary.json")) << "the simulation's outputs are gone";
  EXPECT_TRUE(fs::exists(tmp / "out/timeseries.csv"));
  EXPECT_FALSE(fs::exists(tmp / "run.mp4"));
  EXPECT_FALSE(fs::exists(tmp / "run.mp4.partial"));
}

TEST(VideoCliTest, InterruptedRunLeavesAPlayableVideo) {
  ASSERT_TRUE(FindExecutable("ffmpeg") && FindExecutable("ffprobe")) << "ffmpeg and ffprobe are needed (scripts/install-deps.sh)";
  TempDir tmp("video-sigint");
  const std::string video = tmp / "run.mp4";
  const std::string frames = tmp / "frames";
  Subprocess child({FORMSIM_BINARY, "run", "--no-plots", "--resolution", "160x120", "--fps", "10",
                    "--speed", "0.5", "--out", tmp / "out", "--video", video, "--frames", frames},
                   tmp.path().string());
  // The event: the third frame's PNG exists. The pipeline hands each frame to its sinks in order,
  // the encoder first, so frames 0-2 have then reached ffmpeg. Then Ctrl-C.
  const std::string third_frame = (fs::path(frames) / "frame_000002.png").string();
  ASSERT_TRUE(reliability::WaitFor([&] { return fs::exists(third_frame); }, std::chrono::seconds(60)))
      << "no third frame within 60 s; stderr:\n" << child.StderrSoFar();
  child.Signal(SIGINT);
  const ProcessResult r = child.Wait(std::chrono::seconds(60));
  EXPECT_EQ(r.exit_status, 130) << Describe(r);
  const auto probe = Probe(video, tmp);
  EXPECT_EQ(probe.count("codec_name") ? probe.at("codec_name") : "", "h264") << "video not playable";
  EXPECT_GT(probe.count("nb_read_frames") ? std::stoi(probe.at("nb_read_frames")) : 0, 1);
  EXPECT_TRUE(fs::exists(tmp / "out/summary.json"));
}

}  // namespace
}  // namespace formsim
