#pragma once
/// @file
/// Child processes without a shell: posix_spawn with file actions, pipes, wait and terminate,
/// each handle owned by an RAII object. Used by `formsim plot` (the matplotlib scripts) and the
/// video encoder (ffmpeg).

#include <sys/types.h>

#include <csignal>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

namespace formsim {

/// A file descriptor, closed on destruction.
class UniqueFd {
 public:
  explicit UniqueFd(int fd = -1) : fd_(fd) {}
  ~UniqueFd() { Reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.Release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  /// Closes the descriptor (if any); get() is then -1.
  void Reset();
  /// Gives up ownership without closing; returns the descriptor.
  int Release();

 private:
  int fd_;
};

/// Both ends of a pipe, close-on-exec: a child gets an end only through a Dup2 file action.
struct Pipe {
  UniqueFd read_end;
  UniqueFd write_end;
};

/// @throws std::system_error if pipe2 fails.
Pipe MakePipe();

/// How the child is set up between fork and exec.
struct SpawnOptions {
  /// One step of the child's file setup, applied in order.
  struct FileAction {
    int target_fd = -1;  ///< the child's descriptor (STDIN_FILENO, ...)
    int source_fd = -1;  ///< dup2(source_fd, target_fd) when path is empty
    std::string path;    ///< else open(path, flags, 0666) as target_fd
    int flags = 0;
  };

  /// The child's @p target_fd becomes a copy of our @p fd (which must stay open until the
  /// spawn).
  SpawnOptions& Dup2(int fd, int target_fd);
  /// The child opens @p path with @p flags (O_RDONLY, O_WRONLY | O_CREAT, ...) as @p target_fd.
  SpawnOptions& Open(int target_fd, std::string path, int flags);

  std::vector<FileAction> file_actions;
  /// The child leads a process group of its own, so that the terminal's Ctrl-C reaches us only.
  bool own_process_group = false;
  /// SIGPIPE, SIGINT and SIGTERM get their default dispositions in the child and its signal mask
  /// is emptied: it must not inherit an ignored SIGPIPE or a blocked signal from us.
  bool default_signals = false;
};

/// How a child ended.
struct ChildExit {
  std::optional<int> exit_status;  ///< its exit code, when it exited
  int term_signal = 0;             ///< the signal that killed it, or 0

  bool succeeded() const { return exit_status == 0; }
};

/// One running child. Not copyable; movable. The destructor of a child not yet waited for
/// terminates it (SIGTERM) and waits, so no child outlives its owner as a zombie.
class ChildProcess {
 public:
  /// No child.
  ChildProcess() = default;
  /// Starts @p program (a path: no PATH search) with @p argv (argv[0] first).
  /// @throws std::system_error with the errno of the failure (ENOENT for a missing program,
  ///         EACCES for one that is not executable) and a message naming @p program.
  ChildProcess(const std::string& program, const std::vector<std::string>& argv,
               const SpawnOptions& options = {});
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The child's process id; -1 when there is none or it has been waited for.
  pid_t pid() const { return pid_; }
  bool running() const { return pid_ > 0; }

  /// Waits for the child to end (retrying on EINTR) and reaps it.
  /// @throws std::logic_error if there is no child; std::system_error if waitpid fails (the
  ///         child is then given up: pid() is -1).
  ChildExit Wait();
  /// Reaps the child if it has ended, without blocking: its exit then, else nothing (still
  /// running). Lets a caller wait with a deadline.
  /// @throws std::logic_error if there is no child; std::system_error if waitpid fails (the
  ///         child is then given up: pid() is -1).
  std::optional<ChildExit> TryWait();
  /// Sends @p signal_number to the child without waiting (Ctrl-C from a test, say). No-op
  /// without a child.
  void Signal(int signal_number) const;
  /// Sends @p signal_number to the child and waits for it. No-op without a child. Never throws;
  /// a child that cannot be waited for is given up.
  void Terminate(int signal_number = SIGTERM);

 private:
  pid_t pid_ = -1;
};

}  // namespace formsim
