// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <radar_extract/error.hpp>

namespace radar_extract::eval {

/// What one unit costs, measured on a few scans of the study itself.
struct unit_cost {
  double seconds_per_scan = 0.0;         ///< the slowest extractor's extraction + odometry per scan
  double render_seconds_per_scan = 0.0;  ///< producing (simulating or reading) one scan
  double process_bytes = 0.0;            ///< the measuring process's peak resident size
  double bytes_per_scan = 0.0;           ///< one scan held in memory
  std::size_t scans_per_unit = 0;        ///< scans each unit runs
  /// Seconds one unit takes on one CPU (its scans produced once, by itself in the worst case).
  [[nodiscard]] double unit_seconds() const {
    return static_cast<double>(scans_per_unit) * (seconds_per_scan + render_seconds_per_scan);
  }
};

/// @brief How to cut `units` units into array tasks, and what each task asks Slurm for.
/// Defaults from a measured cost: about `target_task_minutes` of work per task (at most
/// `max_array_size` tasks), a time limit of twice the estimate plus 5 minutes (the cluster's
/// CPUs may be slower than the machine that measured), and memory for the process plus
/// one sequence of scans per worker thread (a task holds the scans of the sequences its
/// threads are on), with 25 % margin.
struct slurm_job_size {
  std::size_t units_per_task = 1;
  std::size_t tasks = 1;
  std::size_t cpus_per_task = 1;
  std::size_t time_minutes = 1;
  std::size_t memory_mb = 256;

  /// Sizes for `units` units of cost `cost` on `cpus` CPUs per task; a non-zero `units_per_task`,
  /// `time_minutes` or `memory_mb` is taken as given instead of the estimate.
  [[nodiscard]] static slurm_job_size estimate(const unit_cost& cost, std::size_t units,
                                               std::size_t cpus, std::size_t units_per_task = 0,
                                               std::size_t time_minutes = 0,
                                               std::size_t memory_mb = 0,
                                               double target_task_minutes = 30.0,
                                               std::size_t max_array_size = 1000) {
    if (units == 0) throw input_error("slurm job size", "no unit to run");
    if (cpus == 0) throw input_error("--cpus-per-task", "must be at least 1");
    slurm_job_size s;
    s.cpus_per_task = cpus;
    const double unit_s = std::max(cost.unit_seconds(), 1e-3);
    if (units_per_task == 0) {
      const double fit =
          std::floor(target_task_minutes * 60.0 * static_cast<double>(cpus) / unit_s);
      units_per_task = static_cast<std::size_t>(std::clamp(fit, 1.0, static_cast<double>(units)));
      units_per_task = std::max(units_per_task, (units + max_array_size - 1) / max_array_size);
    }
    s.units_per_task = std::min(units_per_task, units);
    s.tasks = (units + s.units_per_task - 1) / s.units_per_task;
    const double rounds =
        std::ceil(static_cast<double>(s.units_per_task) / static_cast<double>(cpus));
    s.time_minutes = time_minutes
                         ? time_minutes
                         : static_cast<std::size_t>(std::ceil(2.0 * rounds * unit_s / 60.0)) + 5;
    if (memory_mb) {
      s.memory_mb = memory_mb;
    } else {
      const double sequence_bytes = cost.bytes_per_scan * static_cast<double>(cost.scans_per_unit);
      const double bytes = 1.25 * (cost.process_bytes + static_cast<double>(cpus) * sequence_bytes);
      const double mb = std::ceil(bytes / (1024.0 * 1024.0) / 64.0) * 64.0;
      s.memory_mb = std::max<std::size_t>(256, static_cast<std::size_t>(mb));
    }
    return s;
  }
};

}  // namespace radar_extract::eval
