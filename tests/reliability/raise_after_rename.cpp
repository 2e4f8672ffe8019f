// SPDX-License-Identifier: BSD-3-Clause
// LD_PRELOAD shim for check_interrupt_cleanup.py: right after the rename() whose source is
// RADAR_EXTRACT_RAISE_AFTER_RENAME_FROM, or whose target is RADAR_EXTRACT_RAISE_AFTER_RENAME_TO
// (exact paths), the program raises SIGTERM. A signal then arrives at that exact point of a
// publish, with no timing involved. Every rename() onto RADAR_EXTRACT_FAIL_RENAME_TO fails with
// EACCES instead (a publish whose second rename and whose undo both fail).
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include <dlfcn.h>

namespace {

bool names(const char* variable, const char* path) {
  const char* wanted = std::getenv(variable);
  return wanted != nullptr && std::strcmp(wanted, path) == 0;
}

}  // namespace

extern "C" int rename(const char* from, const char* to) noexcept {
  using rename_function = int (*)(const char*, const char*) noexcept;
  static const auto real = reinterpret_cast<rename_function>(::dlsym(RTLD_NEXT, "rename"));
  if (names("RADAR_EXTRACT_FAIL_RENAME_TO", to)) {
    errno = EACCES;
    return -1;
  }
  const int result = real(from, to);
  if (result == 0 && (names("RADAR_EXTRACT_RAISE_AFTER_RENAME_FROM", from) ||
                      names("RADAR_EXTRACT_RAISE_AFTER_RENAME_TO", to)))
    std::raise(SIGTERM);
  return result;
}
