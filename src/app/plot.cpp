#include "formsim/app/plot.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "formsim/app/data_dir.hpp"
#include "formsim/io/child_process.hpp"

namespace formsim {
namespace {

// Debian's interpreter, which has python3-matplotlib; not whatever `python3` is on PATH.
constexpr const char* kPython = "/usr/bin/python3";

std::string ErrnoText(int error) { return std::strerror(error); }

/// Reads both pipes to their end (together, so a chatty child cannot block on a full pipe).
void ReadBoth(int out_fd, std::string& out, int err_fd, std::string& err) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  std::string* sinks[2] = {&out, &err};
  int open_count = 2;
  char buf[4096];
  while (open_count > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("poll: " + ErrnoText(errno));
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || fds[k].revents == 0) continue;
      const ssize_t n = ::read(fds[k].fd, buf, sizeof(buf));
      if (n > 0) {
        sinks[k]->append(buf, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        fds[k].fd = -1;  // end of file (or an error: treat as the end)
        --open_count;
      }
    }
  }
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

/// Runs `/usr/bin/python3 <DataDir()>/scripts/<script> <args...>` (no shell), stdin from
/// /dev/null; returns the lines it printed on stdout. Its stderr is captured: on success it is
/// passed on to ours (warnings); on failure its last line, the script's one-line error, becomes
/// the exception's message.
std::vector<std::string> RunPlotScript(const std::string& script,
                                       const std::vector<std::string>& args) {
  const std::string script_path = DataDir() + "/scripts/" + script;
  if (::access(script_path.c_str(), R_OK) != 0) {
    throw std::runtime_error("formsim plot: cannot read " + script_path + ": " + ErrnoText(errno) +
                             " (set FORMSIM_DATA_DIR to formsim's source folder)");
  }

  std::vector<std::string> argv = {kPython, script_path};
  argv.insert(argv.end(), args.begin(), args.end());

  // MakePipe and Wait throw std::system_error, "pipe2: ..." and "waitpid: ...".
  Pipe out = MakePipe();
  Pipe err = MakePipe();
  SpawnOptions options;
  options.Open(STDIN_FILENO, "/dev/null", O_RDONLY);
  options.Dup2(out.write_end.get(), STDOUT_FILENO);
  options.Dup2(err.write_end.get(), STDERR_FILENO);

  ChildProcess child;
  try {
    child = ChildProcess(kPython, argv, options);
  } catch (const std::system_error& e) {
    throw std::runtime_error(std::string("formsim plot: cannot run ") + kPython + ": " +
                             e.code().message());
  }
  out.write_end.Reset();  // so that the reads end when the child exits
  err.write_end.Reset();

  std::string out_text;
  std::string err_text;
  try {
    ReadBoth(out.read_end.get(), out_text, err.read_end.get(), err_text);
  } catch (...) {
    out.read_end.Reset();  // a child still writing gets EPIPE instead of blocking the wait
    err.read_end.Reset();
    try {
      child.Wait();
    } catch (const std::system_error&) {
    }
    throw;
  }
  const ChildExit status = child.Wait();

  const std::vector<std::string> err_lines = Lines(err_text);
  if (status.succeeded()) {
    if (!err_text.empty()) std::cerr << err_text << (err_text.back() == '\n' ? "" : "\n");
    return Lines(out_text);
  }
  if (!err_lines.empty()) throw std::runtime_error(err_lines.back());
  if (status.term_signal != 0) {
    throw std::runtime_error("formsim plot: " + script + " killed by signal " +
                             std::to_string(status.term_signal));
  }
  throw std::runtime_error("formsim plot: " + script + " failed with exit status " +
                           std::to_string(status.exit_status.value_or(-1)));
}

}  // namespace

std::vector<std::string> PlotRun(const std::string& run_dir) {
  return RunPlotScript("plot_run.py", {run_dir});
}

std::vector<std::string> PlotStudy(const std::string& study_dir) {
  return RunPlotScript("plot_study.py", {study_dir});
}

bool IsStudyFolder(const std::string& dir) {
  return ::access((dir + "/study.json").c_str(), F_OK) == 0;
}

void PlotComparison(const std::string& out_dir,
                    const std::vector<std::pair<std::string, std::string>>& label_dirs) {
  if (label_dirs.empty()) throw std::invalid_argument("PlotComparison: no runs to compare");
  std::vector<std::string> args = {out_dir};
  for (const auto& [label, dir] : label_dirs) {
    if (label.empty() || label.find('=') != std::string::npos) {
      throw std::invalid_argument("PlotComparison: label '" + label +
                                  "' must be non-empty and hold no '='");
    }
    args.push_back(label + "=" + dir);
  }
  RunPlotScript("plot_compare.py", args);
}

}  // namespace formsim
