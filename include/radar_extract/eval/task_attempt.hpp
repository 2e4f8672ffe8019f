// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include <radar_extract/error.hpp>

namespace radar_extract::eval {

/// @brief What one array task of a study left behind: written when it starts ("started"),
/// rewritten when it ends ("finished", with how many of its units failed). A task killed by
/// Slurm (time limit, memory, scancel, node failure) leaves "started", which is how a killed
/// task is told from one that never ran (no file). Written by atomic rename.
struct task_attempt {
  std::string state;             ///< "started" or "finished"
  std::string job;               ///< Slurm job id of the task ("<array job>_<index>"), or empty
  std::string log;               ///< the task's log file
  std::string host;              ///< the node it ran on
  std::size_t failed_units = 0;  ///< units that threw (finished tasks)

  [[nodiscard]] std::string to_text() const {
    return "state " + state + "\njob " + job + "\nlog " + log + "\nhost " + host +
           "\nfailed_units " + std::to_string(failed_units) + "\n";
  }
  /// Parses `to_text()`; unknown lines are ignored, a missing state throws naming `where`.
  [[nodiscard]] static task_attempt parse(const std::string& text, const std::string& where) {
    task_attempt a;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      const auto sp = line.find(' ');
      const std::string k = line.substr(0, sp),
                        v = sp == std::string::npos ? "" : line.substr(sp + 1);
      if (k == "state") a.state = v;
      if (k == "job") a.job = v;
      if (k == "log") a.log = v;
      if (k == "host") a.host = v;
      if (k == "failed_units") a.failed_units = std::stoul(v.empty() ? "0" : v);
    }
    if (a.state != "started" && a.state != "finished")
      throw input_error(where, "not a task attempt (no 'state started|finished' line)");
    return a;
  }
  void save(const std::filesystem::path& file) const {
    const auto tmp = file.parent_path() / ("." + file.filename().string() + ".tmp");
    {
      std::ofstream out(tmp, std::ios::trunc);
      out << to_text();
      if (!out) throw input_error(tmp.string(), "cannot write");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) throw input_error(file.string(), "cannot rename into place: " + ec.message());
  }
  [[nodiscard]] static std::optional<task_attempt> load(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    return parse(text.str(), file.string());
  }
};

}  // namespace radar_extract::eval
