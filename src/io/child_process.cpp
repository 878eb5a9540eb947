#include "formsim/io/child_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <utility>

extern char** environ;

namespace formsim {
namespace {

void Check(int error, const std::string& what) {
  if (error != 0) throw std::system_error(error, std::generic_category(), what);
}

/// posix_spawn_file_actions_t, destroyed on destruction.
class FileActions {
 public:
  explicit FileActions(const std::vector<SpawnOptions::FileAction>& steps) {
    Check(::posix_spawn_file_actions_init(&actions_), "posix_spawn_file_actions_init");
    try {
      for (const SpawnOptions::FileAction& a : steps) {
        if (a.path.empty()) {
          Check(::posix_spawn_file_actions_adddup2(&actions_, a.source_fd, a.target_fd),
                "posix_spawn_file_actions_adddup2");
        } else {
          Check(::posix_spawn_file_actions_addopen(&actions_, a.target_fd, a.path.c_str(), a.flags,
                                                   0666),
                "posix_spawn_file_actions_addopen " + a.path);
        }
      }
    } catch (...) {
      ::posix_spawn_file_actions_destroy(&actions_);
      throw;
    }
  }
  ~FileActions() { ::posix_spawn_file_actions_destroy(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  const posix_spawn_file_actions_t* get() const { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
};

/// posix_spawnattr_t, destroyed on destruction.
class SpawnAttributes {
 public:
  explicit SpawnAttributes(const SpawnOptions& options) {
    Check(::posix_spawnattr_init(&attr_), "posix_spawnattr_init");
    short flags = 0;
    if (options.default_signals) {
      sigset_t defaults;
      sigemptyset(&defaults);
      sigaddset(&defaults, SIGPIPE);
      sigaddset(&defaults, SIGINT);
      sigaddset(&defaults, SIGTERM);
      sigset_t none;
      sigemptyset(&none);
      ::posix_spawnattr_setsigdefault(&attr_, &defaults);
      ::posix_spawnattr_setsigmask(&attr_, &none);
      flags |= POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK;
    }
    if (options.own_process_group) {
      ::posix_spawnattr_setpgroup(&attr_, 0);
      flags |= POSIX_SPAWN_SETPGROUP;
    }
    ::posix_spawnattr_setflags(&attr_, flags);
  }
  ~SpawnAttributes() { ::posix_spawnattr_destroy(&attr_); }
  SpawnAttributes(const SpawnAttributes&) = delete;
  SpawnAttributes& operator=(const SpawnAttributes&) = delete;
  const posix_spawnattr_t* get() const { return &attr_; }

 private:
  posix_spawnattr_t attr_;
};

}  // namespace

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    Reset();
    fd_ = other.Release();
  }
  return *this;
}

void UniqueFd::Reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

int UniqueFd::Release() { return std::exchange(fd_, -1); }

Pipe MakePipe() {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "pipe2");
  return Pipe{UniqueFd(fds[0]), UniqueFd(fds[1])};
}

SpawnOptions& SpawnOptions::Dup2(int fd, int target_fd) {
  file_actions.push_back({target_fd, fd, "", 0});
  return *this;
}

SpawnOptions& SpawnOptions::Open(int target_fd, std::string path, int flags) {
  if (path.empty()) throw std::invalid_argument("SpawnOptions::Open: empty path");
  file_actions.push_back({target_fd, -1, std::move(path), flags});
  return *this;
}

ChildProcess::ChildProcess(const std::string& program, const std::vector<std::string>& argv,
                           const SpawnOptions& options) {
  if (argv.empty()) throw std::invalid_argument("ChildProcess: argv must hold at least argv[0]");
  const FileActions actions(options.file_actions);
  const SpawnAttributes attributes(options);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  // glibc's posix_spawn reports a failed exec (a missing program, say) as its return value.
  Check(::posix_spawn(&pid, program.c_str(), actions.get(), attributes.get(), args.data(), environ),
        "cannot run " + program);
  pid_ = pid;
}

ChildProcess::~ChildProcess() { Terminate(); }

ChildProcess::ChildProcess(ChildProcess&& other) noexcept : pid_(std::exchange(other.pid_, -1)) {}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    Terminate();
    pid_ = std::exchange(other.pid_, -1);
  }
  return *this;
}

ChildExit ChildProcess::Wait() {
  if (pid_ <= 0) throw std::logic_error("ChildProcess::Wait: no child to wait for");
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) {
      const int e = errno;
      pid_ = -1;
      throw std::system_error(e, std::generic_category(), "waitpid");
    }
  }
  pid_ = -1;
  ChildExit exit;
  if (WIFEXITED(status)) exit.exit_status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) exit.term_signal = WTERMSIG(status);
  return exit;
}

std::optional<ChildExit> ChildProcess::TryWait() {
  if (pid_ <= 0) throw std::logic_error("ChildProcess::TryWait: no child to wait for");
  int status = 0;
  pid_t r = -1;
  while ((r = ::waitpid(pid_, &status, WNOHANG)) < 0 && errno == EINTR) {
  }
  if (r < 0) {
    const int e = errno;
    pid_ = -1;
    throw std::system_error(e, std::generic_category(), "waitpid");
  }
  if (r == 0) return std::nullopt;
  pid_ = -1;
  ChildExit exit;
  if (WIFEXITED(status)) exit.exit_status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) exit.term_signal = WTERMSIG(status);
  return exit;
}

void ChildProcess::Signal(int signal_number) const {
  if (pid_ > 0) ::kill(pid_, signal_number);
}

void ChildProcess::Terminate(int signal_number) {
  if (pid_ <= 0) return;
  ::kill(pid_, signal_number);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
}

}  // namespace formsim
