// ChildProcess against real programs (/bin/sh, cat, grep): exit statuses, a pipe round trip,
// the error for a missing program, terminate and reap, process group and signal defaults.

#include "formsim/io/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>

namespace formsim {
namespace {

// Everything readable from @p fd until end of file.
std::string ReadAll(int fd) {
  std::string text;
  char buf[256];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n > 0) {
      text.append(buf, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      return text;
    }
  }
}

// Runs `/bin/sh -c SCRIPT` with stdout into a pipe; returns what it printed.
std::string ShellOutput(const std::string& script, SpawnOptions options = {}) {
  Pipe out = MakePipe();
  options.Dup2(out.write_end.get(), STDOUT_FILENO);
  ChildProcess child("/bin/sh", {"sh", "-c", script}, options);
  out.write_end.Reset();
  const std::string text = ReadAll(out.read_end.get());
  EXPECT_TRUE(child.Wait().succeeded()) << script;
  return text;
}

bool IsAlive(pid_t pid) { return ::kill(pid, 0) == 0; }

TEST(ChildProcessTest, ReportsTheExitStatus) {
  for (const int code : {0, 1, 7, 255}) {
    ChildProcess child("/bin/sh", {"sh", "-c", "exit " + std::to_string(code)});
    EXPECT_TRUE(child.running());
    const ChildExit exit = child.Wait();
    ASSERT_TRUE(exit.exit_status.has_value()) << code;
    EXPECT_EQ(*exit.exit_status, code);
    EXPECT_EQ(exit.term_signal, 0);
    EXPECT_EQ(exit.succeeded(), code == 0);
    EXPECT_FALSE(child.running());
    EXPECT_EQ(child.pid(), -1);
  }
}

TEST(ChildProcessTest, ReportsTheSignalThatKilledIt) {
  ChildProcess child("/bin/sh", {"sh", "-c", "kill -9 $$"});
  const ChildExit exit = child.Wait();
  EXPECT_FALSE(exit.exit_status.has_value());
  EXPECT_EQ(exit.term_signal, SIGKILL);
  EXPECT_FALSE(exit.succeeded());
}

TEST(ChildProcessTest, PipesRoundTripThroughCat) {
  Pipe in = MakePipe();
  Pipe out = MakePipe();
  SpawnOptions options;
  options.Dup2(in.read_end.get(), STDIN_FILENO).Dup2(out.write_end.get(), STDOUT_FILENO);
  ChildProcess cat("/bin/cat", {"cat"}, options);
  in.read_end.Reset();  // only cat holds these now: its end of file is our Reset below
  out.write_end.Reset();

  const std::string text = "line one\nline two, 0123456789\n";
  ASSERT_EQ(::write(in.write_end.get(), text.data(), text.size()),
            static_cast<ssize_t>(text.size()));
  in.write_end.Reset();
  EXPECT_EQ(ReadAll(out.read_end.get()), text);
  EXPECT_TRUE(cat.Wait().succeeded());
}

TEST(ChildProcessTest, OpensFilesForTheChild) {
  // stdin from /dev/null: cat copies nothing and ends at once.
  SpawnOptions options;
  options.Open(STDIN_FILENO, "/dev/null", O_RDONLY);
  EXPECT_EQ(ShellOutput("cat; echo end", options), "end\n");
}

TEST(ChildProcessTest, PipesAreCloseOnExec) {
  Pipe pipe = MakePipe();
  EXPECT_TRUE(::fcntl(pipe.read_end.get(), F_GETFD) & FD_CLOEXEC);
  EXPECT_TRUE(::fcntl(pipe.write_end.get(), F_GETFD) & FD_CLOEXEC);
  // So a child does not inherit them: the shell finds no descriptor of that number.
  const std::string fd = std::to_string(pipe.write_end.get());
  EXPECT_EQ(ShellOutput("if [ -e /proc/self/fd/" + fd + " ]; then echo open; else echo closed; fi"),
            "closed\n");
}

TEST(ChildProcessTest, MissingProgramIsAClearError) {
  const std::string program = "/nonexistent/formsim-no-such-program";
  try {
    ChildProcess child(program, {"formsim-no-such-program"});
    FAIL() << "a missing program started";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), ENOENT) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot run " + program), std::string::npos) << e.what();
  }
}

TEST(ChildProcessTest, TerminateEndsAndReapsTheChild) {
  ChildProcess child("/bin/sh", {"sh", "-c", "exec sleep 30"});
  const pid_t pid = child.pid();
  ASSERT_GT(pid, 0);
  child.Terminate();
  EXPECT_FALSE(child.running());
  EXPECT_FALSE(IsAlive(pid)) << "terminated child " << pid << " still exists (not reaped?)";
  child.Terminate();  // no child: nothing happens
}

// cat blocks on a pipe we hold open, so it is certainly running when TryWait first looks; once
// the pipe closes, it ends and TryWait reaps it (within a bounded wait).
TEST(ChildProcessTest, TryWaitReturnsNothingWhileTheChildRunsThenItsExit) {
  Pipe in = MakePipe();
  SpawnOptions options;
  options.Dup2(in.read_end.get(), STDIN_FILENO).Open(STDOUT_FILENO, "/dev/null", O_WRONLY);
  ChildProcess cat("/bin/cat", {"cat"}, options);
  in.read_end.Reset();
  EXPECT_FALSE(cat.TryWait().has_value());
  EXPECT_TRUE(cat.running());
  in.write_end.Reset();
  std::optional<ChildExit> exit;
  for (int k = 0; k < 2000 && !exit; ++k) {  // at most 10 s
    exit = cat.TryWait();
    if (!exit) ::usleep(5000);
  }
  ASSERT_TRUE(exit.has_value()) << "cat did not end within 10 s of its input closing";
  EXPECT_TRUE(exit->succeeded());
  EXPECT_FALSE(cat.running());
  EXPECT_THROW(cat.TryWait(), std::logic_error);
}

TEST(ChildProcessTest, SignalSendsWithoutWaiting) {
  SpawnOptions options;
  options.default_signals = true;
  ChildProcess child("/bin/sh", {"sh", "-c", "exec sleep 30"}, options);
  child.Signal(SIGINT);
  EXPECT_TRUE(child.running()) << "Signal must not reap";
  const ChildExit exit = child.Wait();
  EXPECT_EQ(exit.term_signal, SIGINT);
  child.Signal(SIGINT);  // no child: nothing happens
}

TEST(ChildProcessTest, DestructorEndsAndReapsAChildNotWaitedFor) {
  pid_t pid = -1;
  {
    ChildProcess child("/bin/sh", {"sh", "-c", "exec sleep 30"});
    pid = child.pid();
    ChildProcess moved = std::move(child);
    EXPECT_EQ(child.pid(), -1);
    EXPECT_EQ(moved.pid(), pid);
  }
  EXPECT_FALSE(IsAlive(pid));
}

TEST(ChildProcessTest, OwnProcessGroupOnRequest) {
  // Field 5 of /proc/PID/stat is the process group; $$ is the shell, the spawned child.
  const std::string script = "read -r pid comm state ppid pgid rest < /proc/$$/stat; echo $pid $pgid";
  SpawnOptions own;
  own.own_process_group = true;
  const std::string leader = ShellOutput(script, own);
  const size_t space = leader.find(' ');
  ASSERT_NE(space, std::string::npos) << leader;
  EXPECT_EQ(leader.substr(0, space) + "\n", leader.substr(space + 1)) << "pid pgid: " << leader;

  const std::string inherited = ShellOutput(script);
  EXPECT_EQ(inherited.substr(inherited.find(' ') + 1), std::to_string(::getpgrp()) + "\n");
}

TEST(ChildProcessTest, DefaultSignalsUndoAnIgnoredSigpipe) {
  // Ignored dispositions survive exec; SigIgn in /proc/self/status is a hex mask, bit 12 SIGPIPE.
  struct sigaction ignore {}, old {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ASSERT_EQ(::sigaction(SIGPIPE, &ignore, &old), 0);
  const auto sigpipe_ignored = [](SpawnOptions options) {
    const std::string line = ShellOutput("exec grep SigIgn /proc/self/status", options);
    const unsigned long mask = std::stoul(line.substr(line.find(':') + 1), nullptr, 16);
    return ((mask >> (SIGPIPE - 1)) & 1UL) != 0;
  };
  SpawnOptions defaults;
  defaults.default_signals = true;
  const bool inherited = sigpipe_ignored({});
  const bool reset = sigpipe_ignored(defaults);
  ::sigaction(SIGPIPE, &old, nullptr);
  EXPECT_TRUE(inherited) << "the test's premise: an ignored SIGPIPE is inherited";
  EXPECT_FALSE(reset);
}

}  // namespace
}  // namespace formsim
