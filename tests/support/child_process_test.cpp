// child_process_test.cpp: the tests' child process helper against /bin/sh: lines from a pipe and
// from a file, the environment, bounded waits, SIGKILL after the grace, and no child left behind.
#include "tests/support/child_process.hpp"

#include <gtest/gtest.h>

#include <pthread.h>
#include <signal.h>
#include <stdlib.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <string>

namespace gyrorts::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

child_options shell(const std::string& script) {
  return {.argv = {"/bin/sh", "-c", script}};
}

fs::path scratch(const std::string& name) {
  const auto dir = fs::temp_directory_path() /
                   ("gyrorts-child-process-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool process_exists(pid_t pid) {
  return ::kill(pid, 0) == 0 || errno != ESRCH;
}

TEST(ChildProcess, LinesFromAPipeThenTheUnterminatedRestThenTheExitCode) {
  child_process c(shell("echo one; echo two; printf three; exit 3"));
  EXPECT_EQ(c.read_line(10s), "one");
  EXPECT_EQ(c.read_line(10s), "two");
  EXPECT_EQ(c.read_line(10s), "three");
  EXPECT_EQ(c.read_line(10s), std::nullopt);
  EXPECT_EQ(c.wait(10s), 3);
  EXPECT_FALSE(c.running());
  EXPECT_EQ(c.exit_status(), 3);
  EXPECT_EQ(c.terminating_signal(), 0);
}

TEST(ChildProcess, ExtraEnvironmentOverTheTestsOwn) {
  ::setenv("GYRORTS_CHILD_TEST_KEPT", "kept", 1);
  ::setenv("GYRORTS_CHILD_TEST_SET", "outer", 1);
  auto o =
      shell("echo \"$GYRORTS_CHILD_TEST_KEPT $GYRORTS_CHILD_TEST_SET $GYRORTS_CHILD_TEST_NEW\"");
  o.env = {{"GYRORTS_CHILD_TEST_SET", "inner"}, {"GYRORTS_CHILD_TEST_NEW", "new"}};
  child_process c(std::move(o));
  EXPECT_EQ(c.read_line(10s), "kept inner new");
  EXPECT_EQ(c.wait(10s), 0);
  ::unsetenv("GYRORTS_CHILD_TEST_KEPT");
  ::unsetenv("GYRORTS_CHILD_TEST_SET");
}

TEST(ChildProcess, StdinIsEmpty) {
  child_process c(shell("cat; echo done"));
  EXPECT_EQ(c.read_line(10s), "done");
  EXPECT_EQ(c.wait(10s), 0);
}

TEST(ChildProcess, StdoutAndStderrInFilesALineWaitedForInTheFile) {
  const auto dir = scratch("files");
  auto o = shell("echo out; echo err >&2; echo 'ready on 7'; exec sleep 30");
  o.out = output::file(dir / "stdout");
  o.err = output::file(dir / "stderr");
  child_process c(std::move(o));
  EXPECT_EQ(c.wait_for_line("ready", 10s), "ready on 7");
  EXPECT_TRUE(c.running());
  EXPECT_EQ(c.stop(SIGTERM), 128 + SIGTERM);
  EXPECT_EQ(c.terminating_signal(), SIGTERM);
  EXPECT_EQ(c.out_text(), "out\nready on 7\n");
  EXPECT_EQ(c.err_text(), "err\n");
  EXPECT_EQ(read_file(dir / "stderr"), "err\n");
  fs::remove_all(dir);
}

TEST(ChildProcess, AWaitedForLineThatNeverComesEndsWithTheProgram) {
  const auto dir = scratch("no-line");
  auto o = shell("echo starting; exit 2");
  o.out = output::file(dir / "stdout");
  child_process c(std::move(o));
  const auto before = std::chrono::steady_clock::now();
  EXPECT_EQ(c.wait_for_line("ready", 20s), std::nullopt);
  EXPECT_LT(std::chrono::steady_clock::now() - before, 10s);
  EXPECT_EQ(c.exit_status(), 2);
  fs::remove_all(dir);
}

TEST(ChildProcess, ReadsAndWaitsAreBounded) {
  child_process c(shell("exec sleep 30"));
  const auto before = std::chrono::steady_clock::now();
  EXPECT_EQ(c.read_line(200ms), std::nullopt);
  EXPECT_EQ(c.wait(200ms), std::nullopt);
  const auto took = std::chrono::steady_clock::now() - before;
  EXPECT_GE(took, 400ms);
  EXPECT_LT(took, 10s);
  EXPECT_TRUE(c.running());
  EXPECT_EQ(c.exit_status(), -1);
}

TEST(ChildProcess, StopSendsSigkillAfterTheGrace) {
  // SIGTERM ignored, and so by the program the shell becomes.
  child_process c(shell("trap '' TERM; echo ready; exec sleep 30"));
  ASSERT_EQ(c.read_line(10s), "ready");
  const auto before = std::chrono::steady_clock::now();
  EXPECT_EQ(c.stop(SIGTERM, 300ms), 128 + SIGKILL);
  EXPECT_GE(std::chrono::steady_clock::now() - before, 300ms);
  EXPECT_EQ(c.terminating_signal(), SIGKILL);
  EXPECT_FALSE(c.running());
}

TEST(ChildProcess, SignalsBlockedInTheTestAreNotBlockedInTheChild) {
  sigset_t term, old;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  ASSERT_EQ(::pthread_sigmask(SIG_BLOCK, &term, &old), 0);
  child_process c(shell("echo ready; exec sleep 30"));
  ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
  ASSERT_EQ(c.read_line(10s), "ready");
  EXPECT_EQ(c.stop(SIGTERM, 10s), 128 + SIGTERM);
}

TEST(ChildProcess, NoChildOutlivesItsObject) {
  pid_t pid = -1;
  {
    child_process c(shell("exec sleep 30"));
    pid = c.pid();
    ASSERT_GT(pid, 0);
    EXPECT_TRUE(process_exists(pid));
  }
  // Killed and reaped: not even a zombie is left.
  EXPECT_FALSE(process_exists(pid));
}

TEST(ChildProcess, AProgramThatCannotBeExecutedExits127SayingSo) {
  const auto dir = scratch("missing");
  child_process c({.argv = {(dir / "no-such-program").string()},
                   .out = output::discard(),
                   .err = output::file(dir / "stderr")});
  EXPECT_EQ(c.wait(10s), 127);
  EXPECT_NE(c.err_text().find("cannot execute"), std::string::npos) << c.err_text();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gyrorts::test
