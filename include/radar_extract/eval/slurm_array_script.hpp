// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <radar_extract/error.hpp>

namespace radar_extract::eval {

/// Slurm's time format for `minutes` ("D-HH:MM:SS", days only when needed).
[[nodiscard]] inline std::string slurm_time(std::size_t minutes) {
  const std::size_t days = minutes / (24 * 60), hours = (minutes / 60) % 24, mins = minutes % 60;
  std::string s;
  if (days) s = std::to_string(days) + "-";
  const auto two = [](std::size_t v) { return (v < 10 ? "0" : "") + std::to_string(v); };
  return s + two(hours) + ":" + two(mins) + ":00";
}

/// "0-3,5,7-9": Slurm's --array list of the ascending, distinct `indices`.
[[nodiscard]] inline std::string slurm_array_list(const std::vector<std::size_t>& indices) {
  std::string s;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(indices[i]);
    if (j > i) s += "-" + std::to_string(indices[j]);
    i = j + 1;
  }
  return s;
}

/// A shell word that the shell reads back as `word` exactly (single quotes).
[[nodiscard]] inline std::string shell_quote(const std::string& word) {
  std::string s = "'";
  for (const char c : word) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

/// @brief An `sbatch` array script: one array task per index in `tasks`, each running
/// `command` (already shell-quoted words) with the resources given. Slurm sets
/// SLURM_ARRAY_TASK_ID in every task; the command reads it.
struct slurm_array_script {
  std::string job_name;
  std::vector<std::size_t> tasks;  ///< array indices to run (ascending)
  std::string partition;           ///< empty: the cluster's default partition
  std::size_t time_minutes = 60;   ///< per task
  std::size_t memory_mb = 1024;    ///< per task (--mem, per node = per task: one task per job)
  std::size_t cpus_per_task = 1;
  std::string output;   ///< log file pattern (%A array job id, %a array index)
  std::string chdir;    ///< working directory of every task (relative paths resolve there)
  std::string comment;  ///< what the script runs, a comment line at the top
  std::vector<std::string> command;

  [[nodiscard]] std::string text() const {
    if (tasks.empty()) throw input_error("slurm script " + job_name, "has no array task");
    if (cpus_per_task == 0 || time_minutes == 0 || memory_mb == 0)
      throw input_error("slurm script " + job_name, "needs CPUs, time and memory above zero");
    std::string s = "#!/bin/bash\n# " + comment + "\n";
    s += "#SBATCH --job-name=" + job_name + "\n";
    s += "#SBATCH --array=" + slurm_array_list(tasks) + "\n";
    s += "#SBATCH --ntasks=1\n";
    s += "#SBATCH --cpus-per-task=" + std::to_string(cpus_per_task) + "\n";
    s += "#SBATCH --mem=" + std::to_string(memory_mb) + "M\n";
    s += "#SBATCH --time=" + slurm_time(time_minutes) + "\n";
    if (!partition.empty()) s += "#SBATCH --partition=" + partition + "\n";
    s += "#SBATCH --output=" + output + "\n";
    s += "#SBATCH --chdir=" + chdir + "\n";
    s += "set -euo pipefail\nexec";
    for (const auto& w : command) s += " " + w;
    return s + "\n";
  }
};

}  // namespace radar_extract::eval
