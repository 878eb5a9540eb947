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

// Four flat quadrants: saturated colours show a wrong matrix or range by tens of levels.
RgbImage Quadrants(int width, int height) {
  const std::uint8_t colours[4][3] = {{230, 40, 30}, {20, 200, 60}, {40, 60, 220}, {250, 250, 250}};
  RgbImage f;
  f.Resize(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* c = colours[(y < height / 2 ? 0 : 2) + (x < width / 2 ? 0 : 1)];
      std::copy(c, c + 3, f.rgb.begin() + (static_cast<std::ptrdiff_t>(y) * width + x) * 3);
    }
  }
  return f;
}

// The video is tagged BT.709, limited range, and a player that reads the tags gets back the
// colours formsim rendered: ffmpeg decodes the lossless (crf 0) video to RGB by the tags.
TEST(FfmpegEncoderTest, ColoursSurviveTheRoundTripThroughTheTaggedVideo) {
  const TempDir tmp("encoder_colour");
  VideoEncoderOptions o = SmallVideo(tmp, "colour.mp4");
  o.crf = 0;
  const RgbImage frame = Quadrants(o.width, o.height);
  {
    FfmpegEncoder encoder(o);
    for (int k = 0; k < 5; ++k) encoder.Write(frame);
    encoder.Finish();
  }
  const std::optional<std::string> ffprobe = FindExecutable("ffprobe");
  const std::optional<std::string> ffmpeg = FindExecutable("ffmpeg");
  ASSERT_TRUE(ffprobe && ffmpeg) << "ffmpeg and ffprobe are needed (scripts/install-deps.sh)";
  reliability::Subprocess probe({*ffprobe, "-v", "error", "-select_streams", "v:0", "-show_entries",
                                 "stream=color_space,color_range,color_primaries,color_transfer",
                                 "-of", "default=noprint_wrappers=1", o.output_path},
                                tmp.path().string());
  const reliability::ProcessResult tags = probe.Wait();
  ASSERT_EQ(tags.exit_status, 0) << tags.err;
  for (const char* tag : {"color_space=bt709", "color_range=tv", "color_primaries=bt709", "color_transfer=bt709"}) {
    EXPECT_NE(tags.out.find(tag), std::string::npos) << tag << " not in:\n" << tags.out;
  }
  const std::string raw = (fs::path(tmp.path()) / "first.rgb").string();
  reliability::Subprocess decode({*ffmpeg, "-v", "error", "-i", o.output_path, "-frames:v", "1", "-f", "rawvideo",
                                  "-pix_fmt", "rgb24", raw},
                                 tmp.path().string());
  const reliability::ProcessResult decoded = decode.Wait();
  ASSERT_EQ(decoded.exit_status, 0) << decoded.err;
  std::ifstream in(raw, std::ios::binary);
  const std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(back.size(), frame.rgb.size());
  // Away from the quadrants' borders (where chroma is shared between colours), every channel is
  // back within 3 levels: 8-bit Y'CbCr rounding and ffmpeg's own conversion back.
  int worst = 0;
  for (int y = 2; y < o.height - 2; ++y) {
    for (int x = 2; x < o.width - 2; ++x) {
      if (std::abs(2 * y + 1 - o.height) < 6 || std::abs(2 * x + 1 - o.width) < 6) continue;
      for (int c = 0; c < 3; ++c) {
        const size_t i = (static_cast<size_t>(y) * o.width + x) * 3 + c;
        worst = std::max(worst, std::abs(static_cast<int>(static_cast<std::uint8_t>(back[i])) - frame.rgb[i]));
      }
    }
  }
  EXPECT_LE(worst, 3) << "largest channel difference after the round trip";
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
