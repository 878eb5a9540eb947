#include "formsim/render/ffmpeg_encoder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "formsim/render/yuv.hpp"

namespace formsim {
namespace {

bool IsExecutableFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::string Errno(int e) { return std::strerror(e); }

std::string LastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

std::string FormatNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

std::optional<std::string> FindExecutable(const std::string& name) {
  if (name.empty()) return std::nullopt;
  if (name.find('/') != std::string::npos) {
    return IsExecutableFile(name) ? std::optional<std::string>(name) : std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (IsExecutableFile(candidate)) return candidate;
  }
  return std::nullopt;
}

void VideoEncoderOptions::Validate() const {
  if (output_path.empty()) throw std::invalid_argument("output_path: must not be empty");
  if (width < 16 || height < 16 || width % 2 != 0 || height % 2 != 0) {
    throw std::invalid_argument("resolution " + std::to_string(width) + "x" + std::to_string(height) +
                                ": H.264 in yuv420p needs even sides of at least 16 pixels");
  }
  if (!(std::isfinite(fps) && fps > 0.0 && fps <= 240.0)) {
    throw std::invalid_argument("fps: must be in (0, 240]");
  }
  if (crf < 0 || crf > 51) throw std::invalid_argument("crf: must be in [0, 51]");
  if (nice < 0 || nice > 19) throw std::invalid_argument("nice: must be in [0, 19]");
}

std::vector<std::string> VideoEncoderOptions::Arguments(const std::string& target) const {
  // The frames come converted (yuv.hpp): ffmpeg only encodes, and tags the colours as they are.
  std::vector<std::string> args = {
      program, "-hide_banner", "-loglevel", "error", "-y",
      "-f", "rawvideo", "-pix_fmt", "yuv420p",
      "-s", std::to_string(width) + "x" + std::to_string(height), "-r", FormatNumber(fps),
      "-i", "-", "-an", "-c:v", "libx264", "-preset", "veryfast", "-crf", std::to_string(crf),
      "-pix_fmt", "yuv420p", "-colorspace", "bt709", "-color_primaries", "bt709",
      "-color_trc", "bt709", "-color_range", "tv"};
  if (threads > 0) {
    args.push_back("-threads");
    args.push_back(std::to_string(threads));
  }
  for (const char* a : {"-movflags", "+faststart", "-f", "mp4"}) args.push_back(a);
  args.push_back(target);
  return args;
}

FfmpegEncoder::FfmpegEncoder(const VideoEncoderOptions& options) : options_(options) {
  options_.Validate();
  const std::optional<std::string> program = FindExecutable(options_.program);
  if (!program) throw VideoError("'" + options_.program + "' not found on PATH (install ffmpeg)");
  partial_path_ = options_.output_path + ".partial";

  // ffmpeg's messages go to a private temporary file, read back if it fails.
  char log_template[] = "/tmp/formsim-ffmpeg-XXXXXX";
  const UniqueFd log(::mkstemp(log_template));
  if (!log.valid()) throw VideoError("cannot create a log file for ffmpeg: " + Errno(errno));
  log_path_ = log_template;

  Pipe input;
  try {
    input = MakePipe();
  } catch (const std::system_error& e) {
    std::remove(log_path_.c_str());
    throw VideoError("cannot create a pipe to ffmpeg: " + e.code().message());
  }
  // A dead reader must be an error code, not a signal that ends formsim.
  ::signal(SIGPIPE, SIG_IGN);

  SpawnOptions spawn;
  spawn.Dup2(input.read_end.get(), STDIN_FILENO);
  spawn.Open(STDOUT_FILENO, "/dev/null", O_WRONLY);
  spawn.Dup2(log.get(), STDERR_FILENO);
  spawn.own_process_group = true;  // the terminal's Ctrl-C is for formsim
  spawn.default_signals = true;    // not our ignored SIGPIPE
  try {
    ffmpeg_ = ChildProcess(*program, options_.Arguments(partial_path_), spawn);
  } catch (const std::system_error& e) {
    std::remove(log_path_.c_str());
    throw VideoError("cannot start " + *program + ": " + e.code().message());
  }
  // Below the renderer: llvmpipe's rasteriser threads wait for each other, so an encoder that
  // takes one of them a core stalls the whole frame. Niced, x264 runs in the gaps, and when it
  // falls behind the frame queue fills, the renderer blocks and x264 gets the cores. ffmpeg
  // has not started a thread yet (it waits for its first frame); the group covers its threads.
  if (options_.nice > 0) {
    errno = 0;
    const int own = ::getpriority(PRIO_PROCESS, 0);
    if (errno == 0) ::setpriority(PRIO_PGRP, ffmpeg_.pid(), std::min(19, own + options_.nice));
  }
  input_ = std::move(input.write_end);  // ffmpeg holds the read end and the log now
}

FfmpegEncoder::~FfmpegEncoder() {
  if (finished_) return;
  CloseInput();
  ffmpeg_.Terminate();
  std::remove(partial_path_.c_str());
  std::remove(log_path_.c_str());
}

void FfmpegEncoder::CloseInput() { input_.Reset(); }

std::string FfmpegEncoder::DescribeExit() {
  CloseInput();
  std::string what;
  try {
    const ChildExit exit = ffmpeg_.Wait();
    if (exit.succeeded()) return "";
    if (exit.exit_status) {
      what = "exited with status " + std::to_string(*exit.exit_status);
    } else if (exit.term_signal != 0) {
      what = "was killed by signal " + std::to_string(exit.term_signal);
    }
  } catch (const std::system_error&) {
    what = "could not be waited for";
  }
  const std::string last = LastLine(log_path_);
  return what + (last.empty() ? "" : ": " + last);
}

void FfmpegEncoder::Write(const RgbImage& frame) {
  if (!input_.valid()) throw VideoError("ffmpeg: the video is already closed");
  if (frame.width != options_.width || frame.height != options_.height) {
    throw VideoError("ffmpeg: frame of " + std::to_string(frame.width) + "x" +
                     std::to_string(frame.height) + " for a " + std::to_string(options_.width) + "x" +
                     std::to_string(options_.height) + " video");
  }
  RgbToYuv420(frame, yuv_);
  const std::uint8_t* p = yuv_.data();
  size_t left = yuv_.size();
  while (left > 0) {
    const ssize_t n = ::write(input_.get(), p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      const std::string exit = DescribeExit();
      throw VideoError("ffmpeg stopped reading frames after frame " + std::to_string(frames_) + " (" +
                       (e == EPIPE ? "it " + (exit.empty() ? std::string("exited") : exit) : Errno(e)) + ")");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  ++frames_;
}

void FfmpegEncoder::Finish() {
  if (finished_) return;
  finished_ = true;
  const std::string exit = ffmpeg_.running() ? DescribeExit() : "had already stopped";
  std::remove(log_path_.c_str());
  if (!exit.empty()) {
    std::remove(partial_path_.c_str());
    throw VideoError("ffmpeg " + exit + "; " + options_.output_path + " not written");
  }
  if (std::rename(partial_path_.c_str(), options_.output_path.c_str()) != 0) {
    const int e = errno;
    std::remove(partial_path_.c_str());
    throw VideoError(options_.output_path + ": cannot rename the finished video into place (" + Errno(e) + ")");
  }
}

}  // namespace formsim
