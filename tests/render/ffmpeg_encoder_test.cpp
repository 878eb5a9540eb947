// FfmpegEncoder against the real ffmpeg: the process it starts, and how nice that process runs.

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli/subprocess.hpp"
#include "formsim/render/ffmpeg_encoder.hpp"

namespace formsim {
namespace {

namespace fs = std::filesystem;
using reliability::TempDir;

// The niceness of every thread of process @p pid, from /proc (field 19 of each task's stat).
std::vector<int> ThreadNiceness(pid_t pid) {
  std::vector<int> nice;
  const fs::path tasks = fs::path("/proc") / std::to_string(pid) / "task";
  std::error_code ec;
  for (const fs::directory_entry& task : fs::directory_iterator(tasks, ec)) {
    std::ifstream in(task.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t paren = stat.rfind(')');  // the command name may hold spaces
    if (paren == std::string::npos) continue;
    std::istringstream fields(stat.substr(paren + 2));
    std::string field;
    for (int k = 3; k <= 19 && fields >> field; ++k) {
      if (k == 19) nice.push_back(std::stoi(field));
    }
  }
  return nice;
}

int OwnNiceness() {
  errno = 0;
  const int n = ::getpriority(PRIO_PROCESS, 0);
  EXPECT_EQ(errno, 0);
  return n;
}

RgbImage GreyFrame(int width, int height, int k) {
  RgbImage f;
  f.Resize(width, height);
  std::fill(f.rgb.begin(), f.rgb.end(), static_cast<std::uint8_t>(40 + 5 * k));
  return f;
}

// A 64x48 video in @p tmp, with the defaults otherwise.
VideoEncoderOptions SmallVideo(const TempDir& tmp, const std::string& name) {
  VideoEncoderOptions o;
  o.output_path = (fs::path(tmp.path()) / name).string();
  o.width = 64;
  o.height = 48;
  return o;
}

// Writes frames until x264 has started its threads (or 120 s pass: at nice 19 beside a
// parallel test suite ffmpeg gets a small share of the cores, and it took 12 s to start in one
// CI run); returns every thread's nice.
std::vector<int> NicenessWhileEncoding(FfmpegEncoder& encoder, const VideoEncoderOptions& o) {
  std::vector<int> nice;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  for (int k = 0; std::chrono::steady_clock::now() < deadline; ++k) {
    encoder.Write(GreyFrame(o.width, o.height, k % 20));
    nice = ThreadNiceness(encoder.pid());
    if (nice.size() > 1) break;  // the main thread and x264's
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return nice;
}

// The renderer comes first: ffmpeg and every thread it starts (x264's) run 19 nicer than formsim
// (capped at 19), and the video is still written whole.
TEST(FfmpegEncoderTest, FfmpegAndItsThreadsRunNicerThanTheRenderer) {
  const TempDir tmp("encoder_nice");
  const VideoEncoderOptions o = SmallVideo(tmp, "nice.mp4");
  ASSERT_EQ(o.nice, 19);
  FfmpegEncoder encoder(o);
  ASSERT_GT(encoder.pid(), 0);
  const std::vector<int> nice = NicenessWhileEncoding(encoder, o);
  ASSERT_GT(nice.size(), 1u) << "x264 started no thread within 120 s";
  const int expected = std::min(19, OwnNiceness() + 19);
  for (int n : nice) EXPECT_EQ(n, expected);
  encoder.Finish();
  EXPECT_GT(fs::file_size(o.output_path), 0u);
}

TEST(FfmpegEncoderTest, NiceZeroLeavesFfmpegAtTheRenderersNiceness) {
  const TempDir tmp("encoder_nice0");
  VideoEncoderOptions o = SmallVideo(tmp, "plain.mp4");
  o.nice = 0;
  FfmpegEncoder encoder(o);
  const std::vector<int> nice = NicenessWhileEncoding(encoder, o);
  ASSERT_GT(nice.size(), 1u);
  for (int n : nice) EXPECT_EQ(n, OwnNiceness());
  encoder.Finish();
}

TEST(FfmpegEncoderTest, NicenessOutsideZeroToNineteenIsRefused) {
  VideoEncoderOptions o;
  o.output_path = "unused.mp4";
  for (int bad : {-1, 20}) {
    o.nice = bad;
    try {
      o.Validate();
      ADD_FAILURE() << "nice " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("nice"), std::string::npos) << e.what();
    }
  }
  o.nice = 0;
  EXPECT_NO_THROW(o.Validate());
}

}  // namespace
}  // namespace formsim
