// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstddef>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/syscall.h>
#endif

namespace radar_extract::io {

/// @brief Temporary outputs (staged files, staging folders) removed when the program is stopped
/// by SIGINT or SIGTERM (Ctrl-C, a scheduler's time limit), when destructors do not run.
///
/// Opt-in: nothing happens until a program calls `remove_on_interrupt()`, which installs the
/// handlers (the example programs do, from examples/common/program.hpp); a library user who
/// does not call it keeps its own signal dispositions and no path is recorded. Afterwards each
/// `interrupt_cleanup` entry records its path in a fixed table of C strings for its lifetime.
/// The handler is async-signal-safe: it only `unlink`s the recorded files (and empties recorded
/// folders with openat/getdents64/unlinkat), then restores the default action and re-raises the
/// signal, so the exit status still says which signal stopped the program. A signal that was
/// ignored when the handlers were installed (SIGINT of a background job) stays ignored.
/// Best effort by design: a path longer than `max_path` or beyond `slots` entries is not
/// recorded (its destructor still removes it on a normal exit).
///
/// A publish of several renames (simulate: the earlier output aside, the new one in place)
/// holds a `signals_deferred` across them: a SIGINT or SIGTERM arriving meanwhile, in any
/// thread, is acted on when the last `signals_deferred` ends, so the handler never sees a
/// half-done publish.
class interrupt_cleanup {
 public:
  static constexpr std::size_t slots = 64;
  static constexpr std::size_t max_path = 1024;
  enum class kind { file, folder };

  /// Records `path` until destruction (no-op before `remove_on_interrupt()`).
  explicit interrupt_cleanup(const std::filesystem::path& path, kind k = kind::file) noexcept {
    if (!table().enabled.load(std::memory_order_acquire)) return;
    const auto& text = path.native();
    if (text.size() >= max_path) return;
    for (std::size_t i = 0; i < slots; ++i) {
      entry& e = table().entries[i];
      int expected = free_slot;
      if (!e.state.compare_exchange_strong(expected, filling, std::memory_order_acquire)) continue;
      std::memcpy(e.path.data(), text.c_str(), text.size() + 1);
      e.is_folder = k == kind::folder;
      e.state.store(ready, std::memory_order_release);
      slot_ = static_cast<int>(i);
      return;
    }
  }
  interrupt_cleanup(const interrupt_cleanup&) = delete;
  interrupt_cleanup& operator=(const interrupt_cleanup&) = delete;
  ~interrupt_cleanup() {
    if (slot_ >= 0)
      table().entries[static_cast<std::size_t>(slot_)].state.store(free_slot,
                                                                   std::memory_order_release);
  }

  /// Installs the SIGINT and SIGTERM handlers (idempotent); from then on entries are recorded.
  static void remove_on_interrupt() noexcept {
    if (table().enabled.exchange(true)) return;
    for (const int sig : {SIGINT, SIGTERM}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
      struct sigaction act {};
      act.sa_handler = &on_signal;
      ::sigemptyset(&act.sa_mask);
      ::sigaddset(&act.sa_mask, SIGINT);
      ::sigaddset(&act.sa_mask, SIGTERM);  // the other one waits until the files are gone
      ::sigaction(sig, &act, nullptr);
    }
  }

  /// Whether `remove_on_interrupt()` was called.
  [[nodiscard]] static bool enabled() noexcept {
    return table().enabled.load(std::memory_order_acquire);
  }

  /// While one exists, a SIGINT or SIGTERM is recorded instead of acted on; when the last one
  /// ends, the first such signal removes the recorded paths and ends the program as it would
  /// have (the later ones are dropped). Nests and may live in several threads at once (at most
  /// 65535). If a signal is already being acted on in another thread, the constructor waits
  /// for the program to end. No effect before `remove_on_interrupt()`.
  class signals_deferred {
   public:
    signals_deferred() noexcept {
      auto& state = table().deferral;
      int s = state.load(std::memory_order_acquire);
      for (;;) {
        if ((s & ending) != 0) {
          for (;;) ::pause();  // the other thread's handler re-raises the signal
        }
        if (state.compare_exchange_weak(s, s + 1, std::memory_order_acq_rel)) return;
      }
    }
    signals_deferred(const signals_deferred&) = delete;
    signals_deferred& operator=(const signals_deferred&) = delete;
    ~signals_deferred() {
      auto& state = table().deferral;
      int s = state.load(std::memory_order_acquire);
      for (;;) {
        const int pending = (s & ~ending) >> pending_shift;
        if ((s & holders) == 1 && pending != 0) {
          if (state.compare_exchange_weak(s, ending, std::memory_order_acq_rel)) {
            remove_and_reraise(pending);
            // Still here only if this thread blocks the signal: take it now.
            sigset_t set;
            ::sigemptyset(&set);
            ::sigaddset(&set, pending);
            ::pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
            ::_exit(128 + pending);
          }
        } else if (state.compare_exchange_weak(s, s - 1, std::memory_order_acq_rel)) {
          return;
        }
      }
    }
  };

 private:
  static constexpr int free_slot = 0, filling = 1, ready = 2;
  static_assert(std::atomic<int>::is_always_lock_free, "the handler reads the slots");
  // The deferral state, one atomic word: holders count, the pending signal, or `ending` once
  // a thread removes the paths (the program then ends by the signal).
  static constexpr int holders = 0xffff, pending_shift = 16, ending = 1 << 30;
  struct entry {
    std::atomic<int> state{free_slot};
    bool is_folder = false;
    std::array<char, max_path> path{};
  };
  struct registry {
    std::atomic<bool> enabled{false};
    std::atomic<int> deferral{0};
    std::array<entry, slots> entries{};
  };
  static registry& table() noexcept {
    static constinit registry r;  // no initialisation guard the handler could race with
    return r;
  }

  static void on_signal(int sig) {
    auto& state = table().deferral;
    int s = state.load(std::memory_order_acquire);
    for (;;) {
      if ((s & ending) != 0) return;  // another thread removes the paths and ends the program
      if ((s & holders) != 0) {
        if ((s >> pending_shift) != 0) return;  // the first signal is the one acted on
        if (state.compare_exchange_weak(s, s | (sig << pending_shift), std::memory_order_acq_rel))
          return;
      } else if (state.compare_exchange_weak(s, ending, std::memory_order_acq_rel)) {
        break;
      }
    }
    const int saved = errno;
    remove_and_reraise(sig);
    errno = saved;
  }

  /// Removes the recorded paths, restores the default action of `sig` and raises it: in the
  /// handler it is delivered when the handler returns, elsewhere at once; either way the
  /// program ends by `sig`.
  static void remove_and_reraise(int sig) {
    for (entry& e : table().entries) {
      if (e.state.load(std::memory_order_acquire) != ready) continue;
      if (e.is_folder)
        remove_tree(AT_FDCWD, e.path.data(), 0);
      else
        ::unlink(e.path.data());
    }
    ::signal(sig, SIG_DFL);
    ::raise(sig);
  }

  /// Removes `name` (relative to `dir_fd`) and, for a folder, everything below it, with system
  /// calls only. Entries are re-read after each pass, since removing while reading may skip some.
  static void remove_tree(int dir_fd, const char* name, int depth) {
    if (::unlinkat(dir_fd, name, 0) == 0 || (errno != EISDIR && errno != EPERM)) return;
#if defined(__linux__)
    if (depth < 16) {
      const int fd = ::openat(dir_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
      if (fd >= 0) {
        bool removed_any = true;
        for (int pass = 0; pass < 4 && removed_any; ++pass) {
          removed_any = false;
          ::lseek(fd, 0, SEEK_SET);
          alignas(8) char buf[2048];
          long n = 0;
          while ((n = ::syscall(SYS_getdents64, fd, buf, sizeof buf)) > 0) {
            for (long off = 0; off < n;) {
              // struct linux_dirent64: u64 ino, s64 off, u16 reclen, u8 type, char name[]
              unsigned short reclen = 0;
              std::memcpy(&reclen, buf + off + 16, sizeof reclen);
              const char* child = buf + off + 19;
              off += reclen;
              if (std::strcmp(child, ".") == 0 || std::strcmp(child, "..") == 0) continue;
              remove_tree(fd, child, depth + 1);
              removed_any = true;
            }
          }
        }
        ::close(fd);
      }
    }
#else
    (void)depth;
#endif
    ::unlinkat(dir_fd, name, AT_REMOVEDIR);
  }

  int slot_ = -1;
};

}  // namespace radar_extract::io
