#pragma once
/// @file
/// H.264 video through the `ffmpeg` program: frames, converted to BT.709 yuv420p in formsim
/// (yuv.hpp), are written to its stdin through a pipe while it encodes in its own process (so
/// encoding runs beside the simulation, on the other core). No shell is involved: the program is
/// found on PATH and started with posix_spawn.
///
///   ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt yuv420p -s WxH -r FPS -i -
///          -an -c:v libx264 -preset veryfast -crf 20 -pix_fmt yuv420p -colorspace bt709
///          -color_primaries bt709 -color_trc bt709 -color_range tv -movflags +faststart
///          -f mp4 OUT.partial
///
/// The file appears under its own name only when ffmpeg exits with status 0 (rename). ffmpeg runs
/// in its own process group, so a Ctrl-C at the terminal reaches formsim only, which then closes
/// the video properly. SIGPIPE is ignored process-wide once an encoder starts: a dead ffmpeg shows
/// up as EPIPE from write(), reported as a VideoError.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "formsim/io/child_process.hpp"
#include "formsim/render/image.hpp"

namespace formsim {

/// A video could not be written (ffmpeg missing, failed to start, died, or exited non-zero).
class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The full path of the executable @p name: @p name itself if it contains '/', else the first
/// match in $PATH. Empty if there is none.
std::optional<std::string> FindExecutable(const std::string& name);

struct VideoEncoderOptions {
  std::string program = "ffmpeg";  ///< name on PATH or a path
  std::string output_path;         ///< the .mp4 to write
  int width = 1280;                ///< even, pixels
  int height = 720;                ///< even, pixels
  double fps = 30.0;               ///< frames per second of the video (> 0)
  int crf = 20;                    ///< x264 constant rate factor (lower: better, larger)
  int threads = 0;                 ///< x264 threads; 0: ffmpeg's choice (about 1.5 per core)
  int nice = 19;                   ///< ffmpeg runs this much nicer than formsim (0..19, capped at 19)

  /// @throws std::invalid_argument naming the bad field (odd sizes: yuv420p needs even ones).
  void Validate() const;
  /// ffmpeg's arguments (argv[0] first), writing to @p target.
  std::vector<std::string> Arguments(const std::string& target) const;
};

/// One running ffmpeg. Not copyable; the destructor of an unfinished encoder stops ffmpeg and
/// removes the partial file.
class FfmpegEncoder {
 public:
  /// Starts ffmpeg. @throws VideoError if the program is not found or cannot be started.
  explicit FfmpegEncoder(const VideoEncoderOptions& options);
  ~FfmpegEncoder();
  FfmpegEncoder(const FfmpegEncoder&) = delete;
  FfmpegEncoder& operator=(const FfmpegEncoder&) = delete;

  /// Converts one width x height frame and writes it (blocks while the pipe is full).
  /// @throws VideoError if ffmpeg has stopped reading (its exit status and last message).
  void Write(const RgbImage& frame);
  /// Closes ffmpeg's input, waits for it, and renames the file into place.
  /// @throws VideoError if ffmpeg exits with non-zero status or the rename fails.
  void Finish();

  long frames_written() const { return frames_; }
  pid_t pid() const { return ffmpeg_.pid(); }  ///< ffmpeg's process (and process group) id
  const std::string& partial_path() const { return partial_path_; }

 private:
  std::string DescribeExit();  ///< waits for ffmpeg; "exited with status 1: <its last line>"
  void CloseInput();

  VideoEncoderOptions options_;
  std::string partial_path_;
  std::string log_path_;
  ChildProcess ffmpeg_;
  UniqueFd input_;  ///< the write end of ffmpeg's stdin
  std::vector<std::uint8_t> yuv_;  ///< the frame being written, as I420
  long frames_ = 0;
  bool finished_ = false;
};

}  // namespace formsim
