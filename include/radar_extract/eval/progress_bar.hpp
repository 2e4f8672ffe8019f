// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

#include <unistd.h>

namespace radar_extract::eval {

/// Formats seconds as "42 s", "3 min 05 s" or "1 h 02 min".
[[nodiscard]] inline std::string format_duration(double seconds) {
  if (!(seconds >= 0.0)) return "?";
  const auto s = static_cast<long long>(seconds + 0.5);
  char buf[48];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%lld s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%lld min %02lld s", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lld h %02lld min", s / 3600, (s % 3600) / 60);
  return buf;
}

/// @brief One progress bar over a whole job of `total` work items (e.g. scans over all
/// units), safe to advance from several threads. On a terminal it redraws one line at most
/// every 0.2 s; otherwise (a log file, CI) it prints a line every 10 % or every 30 s. The ETA
/// is the remaining work at the average rate so far, shown from 1 % done on.
class progress_bar {
 public:
  progress_bar(std::size_t total, std::string label, std::FILE* out = stderr, bool enabled = true)
      : total_(total),
        label_(std::move(label)),
        out_(out),
        enabled_(enabled),
        tty_(out != nullptr && isatty(fileno(out)) != 0),
        start_(clock::now()),
        last_(start_) {}

  /// Adds `n` finished items (and `units` finished units) and redraws when due.
  void advance(std::size_t n, std::size_t units = 0) {
    const std::lock_guard lock(mutex_);
    done_ += n;
    units_ += units;
    draw(false);
  }
  /// Items done so far.
  [[nodiscard]] std::size_t done() const {
    const std::lock_guard lock(mutex_);
    return done_;
  }
  /// Sets the number of units the label counts ("k/n units").
  void set_units(std::size_t total_units) {
    const std::lock_guard lock(mutex_);
    total_units_ = total_units;
  }
  /// Draws the final state and ends the line.
  void finish() {
    const std::lock_guard lock(mutex_);
    if (tty_ || last_decile_ != 10) draw(true);  // a log already has its 100 % line
    if (enabled_ && out_ && tty_) std::fputc('\n', out_);
  }

 private:
  using clock = std::chrono::steady_clock;

  void draw(bool force) {
    if (!enabled_ || out_ == nullptr) return;
    const auto now = clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    const double fraction = total_ ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
    const int decile = static_cast<int>(fraction * 10.0);
    if (!force) {
      if (tty_ && since < 0.2) return;
      if (!tty_ && decile == last_decile_ && since < 30.0) return;
    }
    last_ = now;
    last_decile_ = decile;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    // No ETA ("?") before 1 % is done: the first items' time includes the job's start-up
    // (a study generates its sequences first), which would predict hours.
    const double eta =
        100 * done_ >= total_ && done_ > 0
            ? elapsed * static_cast<double>(total_ - done_) / static_cast<double>(done_)
            : -1.0;
    constexpr int width = 30;
    std::string bar(width, '.');
    for (int i = 0; i < static_cast<int>(fraction * width) && i < width; ++i)
      bar[static_cast<std::size_t>(i)] = '#';
    std::string units;
    if (total_units_)
      units = "  " + std::to_string(units_) + "/" + std::to_string(total_units_) + " units";
    std::fprintf(out_, "%s%s [%s] %3.0f %%%s  %s elapsed, ETA %s%s", tty_ ? "\r" : "",
                 label_.c_str(), bar.c_str(), 100.0 * fraction, units.c_str(),
                 format_duration(elapsed).c_str(),
                 done_ == total_ ? "0 s" : format_duration(eta).c_str(), tty_ ? "   " : "\n");
    std::fflush(out_);
  }

  std::size_t total_;
  std::string label_;
  std::FILE* out_;
  bool enabled_, tty_;
  clock::time_point start_, last_;
  mutable std::mutex mutex_;
  std::size_t done_ = 0, units_ = 0, total_units_ = 0;
  int last_decile_ = -1;
};

}  // namespace radar_extract::eval
