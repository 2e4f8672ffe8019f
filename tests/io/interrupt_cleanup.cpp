// SPDX-License-Identifier: BSD-3-Clause
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <doctest/doctest.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <radar_extract/io/interrupt_cleanup.hpp>
#include <radar_extract/io/staged_file.hpp>

namespace fs = std::filesystem;
namespace io = radar_extract::io;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(RADAR_EXTRACT_TEST_OUTPUT_DIR) / "interrupt_cleanup" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// How a forked child ended: the signal that stopped it (0 if it exited) and its exit code.
struct ending {
  int signal = 0;
  int code = -1;
};

/// Waits at most 10 s for the child `pid` to end.
ending wait_for(pid_t pid) {
  int status = 0;
  pid_t done = 0;
  for (int i = 0; i < 1000 && (done = ::waitpid(pid, &status, WNOHANG)) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (done == 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    FAIL("the child did not end within 10 s");
  }
  if (WIFSIGNALED(status)) return {WTERMSIG(status), -1};
  return {0, WEXITSTATUS(status)};
}

/// Forks a child that runs `setup` (which stages outputs), reports that it is ready through a
/// pipe and then waits `child_wait_ms` before exiting with code 0; the parent sends `sig` and
/// waits at most 10 s for it to end.
template <class Setup>
ending run_and_signal(int sig, Setup&& setup, int child_wait_ms = 10000) {
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(ready[0]);
    // A fresh program's dispositions, not the test runner's crash handlers.
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    try {
      setup();
    } catch (...) {
      ::_exit(6);  // never back into the test runner from the child
    }
    const char byte = 'r';
    if (::write(ready[1], &byte, 1) != 1) ::_exit(3);
    std::this_thread::sleep_for(std::chrono::milliseconds(child_wait_ms));
    ::_exit(0);  // not stopped by the signal
  }
  ::close(ready[1]);
  pollfd p{ready[0], POLLIN, 0};
  char byte = 0;
  const bool started = ::poll(&p, 1, 10000) == 1 && ::read(ready[0], &byte, 1) == 1;
  ::close(ready[0]);
  if (started) ::kill(pid, sig);
  const ending end = wait_for(pid);
  REQUIRE(started);
  return end;
}

/// Forks a child that runs `body` (which signals itself) and then exits with code 0.
template <class Body>
ending run_child(Body&& body) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    try {
      body();
    } catch (...) {
      ::_exit(6);
    }
    ::_exit(0);
  }
  return wait_for(pid);
}

std::string first_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

/// A publish as simulate's: `dir/seq` (holding old.txt) is replaced by `staging/seq` (new.txt),
/// the earlier one moved into the recorded staging folder first. `between` runs between the
/// two renames, inside a signals_deferred.
template <class Between>
void publish(const fs::path& dir, Between&& between) {
  io::interrupt_cleanup::remove_on_interrupt();
  const fs::path staging = dir / ".simulate.partial-1";
  static io::interrupt_cleanup entry(staging, io::interrupt_cleanup::kind::folder);
  fs::create_directories(staging / "seq");
  std::ofstream(staging / "seq" / "new.txt") << "new\n";
  const io::interrupt_cleanup::signals_deferred publishing;
  fs::rename(dir / "seq", staging / ".seq.replaced");
  between();
  std::ofstream(dir / "ran_on") << "after the signal\n";
  fs::rename(staging / "seq", dir / "seq");
}

fs::path publish_scratch(const std::string& name) {
  const fs::path dir = scratch(name);
  fs::create_directories(dir / "seq");
  std::ofstream(dir / "seq" / "old.txt") << "old\n";
  return dir;
}

/// Both renames done, the earlier sequence gone with the staging folder, nothing else left.
void check_published(const fs::path& dir) {
  CHECK(fs::exists(dir / "ran_on"));  // the handler returned instead of ending the program
  CHECK(first_line(dir / "seq" / "new.txt") == "new");
  CHECK_FALSE(fs::exists(dir / "seq" / "old.txt"));
  CHECK_FALSE(fs::exists(dir / ".simulate.partial-1"));
}

/// A child publishes with `between` run inside the deferral; it must end by `sig` after the
/// publish completed.
template <class Between>
void check_signal_during_publish(const std::string& name, int sig, Between&& between) {
  const fs::path dir = publish_scratch(name);
  const auto end = run_child([&] { publish(dir, between); });
  CHECK(end.signal == sig);
  check_published(dir);
}

/// The names in `dir` that contain `part`.
std::size_t count_containing(const fs::path& dir, const std::string& part) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    n += e.path().filename().string().find(part) != std::string::npos ? 1U : 0U;
  return n;
}

}  // namespace

TEST_CASE("interrupt_cleanup: SIGTERM and SIGINT remove staged files, the status says the signal") {
  for (const int sig : {SIGTERM, SIGINT}) {
    CAPTURE(sig);
    const fs::path dir = scratch("signal");
    std::ofstream(dir / "kept.csv") << "old\n";
    const auto end = run_and_signal(sig, [&] {
      io::interrupt_cleanup::remove_on_interrupt();
      static io::staged_file a(dir / "kept.csv");  // never committed: the old content stays
      static io::staged_file b(dir / "new.csv");
      static io::staged_file done(dir / "done.csv");
      std::ofstream(a.path()) << "half written";
      std::ofstream(done.path()) << "complete\n";
      done.commit();
    });
    CHECK(end.signal == sig);
    CHECK(count_containing(dir, ".partial-") == 0);
    CHECK_FALSE(fs::exists(dir / "new.csv"));
    std::ifstream kept(dir / "kept.csv");
    std::string line;
    std::getline(kept, line);
    CHECK(line == "old");
    CHECK(fs::exists(dir / "done.csv"));  // committed outputs are not touched
  }
}

TEST_CASE("interrupt_cleanup: a recorded folder is removed with everything below it") {
  const fs::path dir = scratch("folder");
  const auto end = run_and_signal(SIGTERM, [&] {
    io::interrupt_cleanup::remove_on_interrupt();
    const fs::path staging = dir / ".simulate.partial-1";
    static io::interrupt_cleanup entry(staging, io::interrupt_cleanup::kind::folder);
    for (const char* sub : {"seq/radar", "seq/applanix", "seq/deeper/a/b/c"}) {
      fs::create_directories(staging / sub);
      for (int i = 0; i < 300; ++i)  // more entries than one getdents64 buffer holds
        std::ofstream(staging / sub / ("scan_with_a_long_name_" + std::to_string(i) + ".png")) << i;
    }
  });
  CHECK(end.signal == SIGTERM);
  CHECK(fs::is_empty(dir));
}

TEST_CASE("interrupt_cleanup: without remove_on_interrupt nothing changes (library users)") {
  const fs::path dir = scratch("opt_out");
  const auto end = run_and_signal(SIGTERM, [&] {
    static io::staged_file a(dir / "x.csv");
    std::ofstream(a.path()) << "half written";
  });
  CHECK(end.signal == SIGTERM);
  CHECK(count_containing(dir, ".partial-") == 1);  // the default action: the file stays
  CHECK_FALSE(io::interrupt_cleanup::enabled());   // this test process never opted in
}

TEST_CASE("interrupt_cleanup: a signal ignored before opting in stays ignored") {
  const auto end = run_and_signal(
      SIGINT,
      [&] {
        std::signal(SIGINT, SIG_IGN);  // as a shell starts a background job
        io::interrupt_cleanup::remove_on_interrupt();
        struct sigaction now {};
        if (::sigaction(SIGINT, nullptr, &now) != 0 || now.sa_handler != SIG_IGN) ::_exit(4);
      },
      300);
  CHECK(end.signal == 0);
  CHECK(end.code == 0);
}

TEST_CASE(
    "interrupt_cleanup: a signal during signals_deferred acts when it ends, after both renames") {
  for (const int sig : {SIGTERM, SIGINT}) {
    CAPTURE(sig);
    check_signal_during_publish("deferred", sig, [&] { ::raise(sig); });
  }
}

TEST_CASE("interrupt_cleanup: while deferred, the first signal wins and nested deferrals wait") {
  check_signal_during_publish("deferred_twice", SIGINT, [] {
    const io::interrupt_cleanup::signals_deferred inner;
    ::raise(SIGINT);
    ::raise(SIGTERM);  // dropped: SIGINT came first
  });                  // the inner deferral ended first; the outer one acts
}

TEST_CASE("interrupt_cleanup: a signal taken by another thread waits for the deferring one") {
  check_signal_during_publish("deferred_thread", SIGTERM, [] {
    std::thread other([] { ::raise(SIGTERM); });  // the handler runs in `other`
    other.join();
  });
}

TEST_CASE("interrupt_cleanup: signals_deferred without a signal changes nothing") {
  const fs::path dir = publish_scratch("deferred_quiet");
  const auto end = run_child([&] { publish(dir, [] {}); });
  CHECK(end.signal == 0);
  CHECK(end.code == 0);
  CHECK(first_line(dir / "seq" / "new.txt") == "new");
  CHECK(fs::exists(dir / ".simulate.partial-1" / ".seq.replaced" / "old.txt"));  // not removed
}
