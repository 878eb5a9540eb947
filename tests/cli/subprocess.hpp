#pragma once
/// @file
/// Runs the real `formsim` binary (or another program) from a test through the project's
/// ChildProcess: no shell, stdout and stderr captured in files (so that a chatty child can never
/// block on a full pipe), exit status or signal reported.

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "formsim/io/child_process.hpp"

namespace formsim::reliability {

/// A fresh, empty folder under the system's temp folder, removed (with its contents) on
/// destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    std::string pattern =
        (std::filesystem::temp_directory_path() / ("formsim-" + tag + "-XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.flush()) throw std::runtime_error("cannot write " + path);
}

/// How a finished child ended.
struct ProcessResult {
  int exit_status = -1;  ///< exit code, or -1 if killed by a signal
  int term_signal = 0;   ///< the signal that killed it, or 0
  std::string out;       ///< everything written to stdout
  std::string err;       ///< everything written to stderr
};

/// One child process running FORMSIM_BINARY (or another program) with the given arguments,
/// stdout/stderr going to files in @p capture_dir, stdin from /dev/null: the project's
/// ChildProcess with three file actions.
class Subprocess {
 public:
  Subprocess(const std::vector<std::string>& argv, const std::string& capture_dir)
      : out_path_(capture_dir + "/stdout.txt"), err_path_(capture_dir + "/stderr.txt") {
    SpawnOptions options;
    options.Open(STDIN_FILENO, "/dev/null", O_RDONLY)
        .Open(STDOUT_FILENO, out_path_, O_WRONLY | O_CREAT | O_TRUNC)
        .Open(STDERR_FILENO, err_path_, O_WRONLY | O_CREAT | O_TRUNC);
    child_ = ChildProcess(argv.at(0), argv, options);
  }
  /// A child still running is killed (SIGKILL) and reaped.
  ~Subprocess() { child_.Terminate(SIGKILL); }
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  pid_t pid() const { return child_.pid(); }
  void Signal(int signal_number) const { child_.Signal(signal_number); }

  /// Waits for the child; kills it (and reports it as killed) after @p timeout.
  ProcessResult Wait(std::chrono::seconds timeout = std::chrono::seconds(120)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::optional<ChildExit> exit;
    while (!(exit = child_.TryWait())) {
      if (std::chrono::steady_clock::now() > deadline) {
        child_.Signal(SIGKILL);
        exit = child_.Wait();
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ProcessResult result;
    result.exit_status = exit->exit_status.value_or(-1);
    result.term_signal = exit->term_signal;
    result.out = ReadText(out_path_);
    result.err = ReadText(err_path_);
    return result;
  }

  /// Current stderr text (while the child runs).
  std::string StderrSoFar() const { return ReadText(err_path_); }

 private:
  std::string out_path_;
  std::string err_path_;
  ChildProcess child_;
};

/// Waits until @p happened() is true, checking every 10 ms; false if @p timeout passes first.
template <typename Event>
bool WaitFor(Event happened, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!happened()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

/// Runs `formsim ARGS...` to the end.
inline ProcessResult RunFormsim(const std::vector<std::string>& args,
                                const std::string& capture_dir) {
  std::vector<std::string> argv = {FORMSIM_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  Subprocess child(argv, capture_dir);
  return child.Wait();
}

}  // namespace formsim::reliability
